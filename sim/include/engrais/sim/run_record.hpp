// What a simulated run tells the front end that ran it in its own process (engrais-sim,
// engrais-bench), through composition::Services: the simulated field fills in the field it built,
// the referee its results once it has stopped. A plain struct, so that the front ends read a run
// without knowing its components.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "engrais/sim/run_outputs.hpp"

namespace engrais::sim {

struct RunRecord {
  // The simulated field's, once it is built (before the run starts).
  std::string field_name;
  int lane_count = -1;  // -1: no simulated field was built
  // The referee's, once it has stopped.
  bool scored = false;
  RunSummary summary;
  std::vector<TrajectorySample> trajectory;                // empty with keep_history false
  std::vector<std::pair<double, double>> findlines_calls;  // (input points, wall seconds)
};

}  // namespace engrais::sim
