// When the corridor stops the robot and when it lets it go again: an obstacle seen in `confirm`
// consecutive checks of a direction stops motion in that direction; motion resumes once no check
// has seen one for `clear_time`. Times in seconds from the caller's clock.
#pragma once

#include <optional>
#include <string>

#include "engrais/obstacle/corridor.hpp"

namespace engrais::obstacle {

struct GateParams {
  double clear_time = 2.0;  // s the corridor must stay clear before the robot moves on
  int confirm = 2;          // consecutive checks that must see it (one noisy scan stops nothing)
};

void validate(const GateParams& params);

class ObstacleGate {
 public:
  explicit ObstacleGate(GateParams params = {});

  // One lidar's check of the corridor in `direction` (+1 ahead, -1 behind).
  void observe(double time, int direction, const CorridorReport& report);
  // Why motion in `direction` must not go on at `time`; empty when it may. direction 0 (a spin
  // or a stop) is never held.
  std::string hold(double time, int direction) const;
  bool holding(double time, int direction) const { return !hold(time, direction).empty(); }

  const GateParams& params() const { return params_; }

 private:
  struct Side {
    int streak = 0;
    std::optional<double> last_seen;  // time of the last confirmed sighting
    CorridorReport last;              // what was seen then
  };
  const Side& side(int direction) const { return direction > 0 ? ahead_ : behind_; }
  Side& side(int direction) { return direction > 0 ? ahead_ : behind_; }

  GateParams params_;
  Side ahead_, behind_;
};

}  // namespace engrais::obstacle
