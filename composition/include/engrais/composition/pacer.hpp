#pragma once

#include "engrais/composition/executor.hpp"

namespace engrais::composition {

// Holds a virtual-clock run back to the wall clock: every `step` of graph time the executor's
// thread sleeps until `rate` times the elapsed wall time has caught up with the graph time, so a
// person can watch a simulated run live (rate 1: real time, 2: twice as fast). The run's events
// and their order are unchanged; only its wall-clock duration grows. Call before the run starts.
void pace_to_wall_clock(Executor& executor, double rate,
                        Duration step = std::chrono::milliseconds(10));

}  // namespace engrais::composition
