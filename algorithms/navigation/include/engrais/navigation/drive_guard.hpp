// What may stop or slow the wheel command after the state machine has chosen it: an obstacle in
// the corridor of the direction of travel, a lidar gone silent (one: on at reduced speed; both:
// the row FSM's silence guard stops), a flat battery, and any stop the caller names (e-stop,
// heartbeat, manual mode). The FSM itself goes on stepping, so the mission resumes where it was
// once the cause has gone.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engrais/navigation/types.hpp"
#include "engrais/obstacle/gate.hpp"

namespace engrais::navigation {

struct DriveGuardParams {
  bool obstacle_stop = false;  // hold the robot for what the corridor checks report
  obstacle::GateParams gate;
  // A lidar whose line sets stop for lidar_timeout while the other's still come: the robot goes
  // on with the other at single_lidar_speed of the command. 0 disables the watch.
  double lidar_timeout = 0.0;  // s
  double single_lidar_speed = 0.5;
  // Below this state of charge (either wheel's report) the robot stops, and stays stopped until
  // a report at or above it; 0 disables the check.
  double battery_min_percent = 0.0;
};

void validate(const DriveGuardParams& params);

struct GuardVerdict {
  WheelCommand command;
  std::string reason;                 // why the command was changed; empty when it was not
  std::vector<std::string> warnings;  // said once per event
  std::vector<std::string> notices;   // the event's end, said once
};

class DriveGuard {
 public:
  explicit DriveGuard(DriveGuardParams params = {});

  void corridor(double time, int direction, const obstacle::CorridorReport& report);
  // A line set from lidar 0 (front) or 1 (back).
  void lines(double time, LidarId lidar);
  // A wheel's state of charge in percent; NaN (not reported) is ignored.
  void battery(double time, const std::string& wheel, double percent);

  // The command to send at `time` instead of `command`; `stop` names a stop the caller imposes
  // (empty: none).
  GuardVerdict apply(double time, const WheelCommand& command, const std::string& stop = "");

  // The lidar that is silent while the other is not, if any.
  std::optional<LidarId> lost_lidar(double time) const;
  const obstacle::ObstacleGate& gate() const { return gate_; }

 private:
  DriveGuardParams params_;
  obstacle::ObstacleGate gate_;
  std::array<std::optional<double>, 2> last_lines_;
  std::optional<double> start_;
  std::optional<LidarId> lost_said_;
  std::map<std::string, std::string> battery_low_;  // per wheel, why, while it is low
  bool battery_said_ = false;
  std::string last_stop_;
  std::string last_obstacle_;
};

}  // namespace engrais::navigation
