// One simulated run: the simulation graph of launch_cfg/ composed with a run's overrides, run on
// the virtual clock, and its results read back from its referee (sim::RunRecord). engrais-sim runs
// one; engrais-bench runs many in parallel.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engrais/composition/graph.hpp"
#include "engrais/composition/host.hpp"
#include "engrais/composition/logger.hpp"
#include "engrais/geometry/types.hpp"
#include "engrais/sim/run_outputs.hpp"

namespace engrais::experiments {

struct SimRunRequest {
  std::filesystem::path graph;  // empty: launch_cfg/sim.yaml
  // Applied to the graph in order before the request's own overrides (graph_overlay.hpp): a
  // calibration, the simulated lidars' mount errors.
  std::vector<std::filesystem::path> overlays;
  std::string field = "engrais1";  // engrais1..4 or a CSV path
  std::string algorithm = "rgop";
  std::uint64_t seed = 1;
  std::string profile;            // simulation profile (realistic, perfect); empty: the graph's
  std::filesystem::path out_dir;  // empty: no files written
  std::optional<int> lanes;
  // A lane pattern ("S-2L-1R-F"): the FSM follows it and the run must drive the lanes it visits.
  std::string pattern;
  std::optional<geometry::Pose2> start;
  std::optional<double> max_time;  // s of simulated time; default: the graph's duration
  // CSV t,left,right (m/s): open-loop commands replace the navigation (the run ends with the
  // script's last command, or at max_time).
  std::filesystem::path script;
  std::shared_ptr<composition::LogSink> log_sink;  // default: a MemorySink (quiet)
  // false: the result has no trajectory nor findlines calls, and the run holds nothing that
  // grows with its length (engrais-sim: the files have them).
  bool keep_history = true;
  // Front ends' hooks: add to the composed graph (the live view), attach to the built host before
  // it runs (a recorder, a pacer) and finish after it ran (close the recording).
  std::function<void(composition::GraphSpec&)> extend_graph;
  std::function<void(composition::Host&)> before_run;
  std::function<void(composition::Host&)> after_run;
};

struct SimRunResult {
  sim::RunSummary summary;
  std::vector<sim::TrajectorySample> trajectory;
  std::vector<std::pair<double, double>> findlines_calls;  // (input points, wall seconds)
  int exit_code = 0;
};

std::filesystem::path default_sim_graph();

// Applies the request's overrides to the simulation graph; throws composition::GraphError for a
// graph without a simulated field and std::invalid_argument for a bad request.
composition::GraphSpec compose_sim_graph(const SimRunRequest& request);

// Runs to the end (the FSM's End or Lost, or max_time). Throws GraphError / std::exception on bad
// input; a run that fails to drive the field is a normal result, not an exception.
SimRunResult run_simulation(const SimRunRequest& request);

// "X,Y,YAW" -> pose; throws std::invalid_argument naming the text.
geometry::Pose2 parse_pose(const std::string& text);

}  // namespace engrais::experiments
