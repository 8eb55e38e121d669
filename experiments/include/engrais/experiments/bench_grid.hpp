// The grid of runs: algorithm x field x seed, planned longest-first, run on a pool of threads (one
// simulated run per thread at a time) and collected by index so that nothing in the results
// depends on which thread finished first.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "engrais/experiments/bench_options.hpp"
#include "engrais/experiments/bench_stats.hpp"
#include "engrais/experiments/sim_run.hpp"
#include "engrais/experiments/start_pose.hpp"
#include "engrais/sim/run_outputs.hpp"

namespace engrais::experiments {

// The paper averaged points and time over the first 500 findlines calls of a run (section 5.2),
// when the lidars still see whole rows; the report's tables do the same.
inline constexpr std::size_t kPaperWindowCalls = 500;
// Calls kept per run for the time-vs-points chart (evenly spaced); the fit uses every call.
inline constexpr std::size_t kChartCallsPerRun = 400;
// The power-law fit leaves out calls with fewer points: below min_model_points a call returns
// before its first iteration, and up to about ten its fixed costs hide how the time grows.
inline constexpr double kFitMinPoints = 10.0;

struct BenchJob {
  std::size_t index = 0;  // canonical: (algorithm * fields + field) * seeds + seed offset
  std::size_t algorithm = 0;
  std::size_t field = 0;
  std::uint64_t seed = 0;
  double cost = 1.0;  // relative wall cost, for ordering and the ETA
};

// One run's figures. Everything but the time columns is a function of (algorithm, field, seed).
struct RunRecord {
  std::string algorithm;
  std::string field;
  std::uint64_t seed = 0;
  bool success = false;
  std::size_t crops_crushed = 0;
  std::size_t lanes_driven = 0;
  std::size_t lane_count = 0;
  double mse = 0.0;  // NaN when no sample fell in a lane
  std::size_t mse_samples = 0;
  std::size_t findlines_calls = 0;
  double points_per_scan = 0.0;  // whole run
  double points_first500 = 0.0;  // first kPaperWindowCalls calls
  double time_mean_ms = 0.0;     // findlines wall time per call, whole run
  double time_median_ms = 0.0;
  double time_p99_ms = 0.0;
  double time_first500_mean_ms = 0.0;   // first kPaperWindowCalls calls
  double time_per_100_points_ms = 0.0;  // time_first500_mean_ms / points_first500 * 100
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  std::string final_state;
  std::string final_reason;        // the FSM's reason for its last transition
  std::string error;               // non-empty when the run threw instead of finishing
  std::size_t lanes_required = 0;  // lanes the run had to drive (0: every lane)
  double distance_m = 0.0;         // path length of the true trajectory
  geometry::Pose2 start;           // the run's start pose, field frame
  double start_along = 0.0;        // the same relative to lane 0 at its first plants
  double start_offset = 0.0;
  double start_yaw = 0.0;
  geometry::Pose2 final_pose;  // last logged true pose

  // Not in runs.csv.
  std::vector<sim::TrajectorySample> trajectory;  // first seed only; stress suite: failures
  std::vector<sim::CrushedCrop> crushed;
  std::vector<std::pair<double, double>> call_sample;  // (points, ms), evenly spaced calls
  LogLogAccumulator loglog;                            // every call, (points, ms)
};

// Relative wall cost of one run of `algorithm` on `field` (from timed engrais-sim runs: Pearl,
// Ruby and Ruby Genetic spend most of the run in findlines).
double estimated_run_cost(const std::string& algorithm, const std::string& field);

// Every combination, sorted by descending cost (ties in canonical order).
std::vector<BenchJob> plan_jobs(const BenchOptions& options);

// Turns a finished run into its record; `keep_trajectory` for the first seed's plot.
RunRecord make_record(const std::string& algorithm, const std::string& field, std::uint64_t seed,
                      const SimRunResult& result, bool keep_trajectory);

// Called (serialised: never from two threads at once) after each run, with the number done.
using RunFinished = std::function<void(const BenchJob&, const RunRecord&, std::size_t done)>;

// Runs the jobs on options.jobs threads; returns the records in canonical order (by index). A run
// that throws gives a record with `error` set; the others still run.
std::vector<RunRecord> run_grid(const BenchOptions& options, const std::vector<BenchJob>& jobs,
                                const RunFinished& on_finished = {});

}  // namespace engrais::experiments
