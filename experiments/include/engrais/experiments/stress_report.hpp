// What engrais-bench --suite stress leaves in its output folder: report.md (success, crushed
// crops, distance driven, distance per failure, cross-track RMS per algorithm; every failure with
// its cause, place and figure; the fields as drawn), runs.csv, fields.csv and failures/*.svg.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "engrais/experiments/bench_grid.hpp"
#include "engrais/experiments/bench_options.hpp"
#include "engrais/experiments/bench_report.hpp"

namespace engrais::experiments {

// Why and where a run failed. Crushed crops come first (each with its position), then what ended
// the drive: the FSM's final state and reason, or the time limit. The place is the robot's pose
// at the first crush, or its last pose, with the lane it was in (-1: outside every lane).
struct FailureExplained {
  std::string cause;
  double x = 0.0;
  double y = 0.0;
  int lane = -1;
};

// Nothing to explain (empty cause) for a successful run.
FailureExplained explain_failure(const RunRecord& run, const sim::Field& field);

// Total distance over failed runs; +inf when nothing failed.
double distance_per_failure(const std::vector<const RunRecord*>& runs);

// One row per run (algorithm, field, seed order) with its start pose, distance, cross-track RMS,
// final state and reason, and the failure's cause and place.
std::string stress_runs_csv(const std::vector<RunRecord>& records,
                            const std::vector<BenchField>& fields);
// One row per field with the family parameters it was drawn with.
std::string stress_fields_csv(const std::vector<BenchField>& fields);
std::string stress_report_markdown(const std::vector<RunRecord>& records, const ReportContext& ctx,
                                   const std::vector<BenchField>& fields);

// failures/<field>_<algorithm>.svg for every failed run that kept its trajectory.
std::string failure_figure_name(const RunRecord& run);

// Writes every file into `dir` (created); throws std::runtime_error on I/O error.
void write_stress_outputs(const std::filesystem::path& dir, const std::vector<RunRecord>& records,
                          const ReportContext& ctx, const std::vector<BenchField>& fields);

}  // namespace engrais::experiments
