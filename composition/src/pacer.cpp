#include "engrais/composition/pacer.hpp"

#include <stdexcept>
#include <thread>

namespace engrais::composition {

void pace_to_wall_clock(Executor& executor, double rate, Duration step) {
  if (!(rate > 0)) throw std::invalid_argument("pacing rate must be positive");
  struct Origin {
    bool set = false;
    Time graph{0};
    std::chrono::steady_clock::time_point wall;
  };
  auto origin = std::make_shared<Origin>();
  executor.add_timer(step, [&executor, rate, origin] {
    const Time now = executor.clock().now();
    if (!origin->set) {
      *origin = {true, now, std::chrono::steady_clock::now()};
      return;
    }
    const auto wall_due =
        origin->wall + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double, std::nano>(
                               static_cast<double>((now - origin->graph).count()) / rate));
    std::this_thread::sleep_until(wall_due);
  });
}

}  // namespace engrais::composition
