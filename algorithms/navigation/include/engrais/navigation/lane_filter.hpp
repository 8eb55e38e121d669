// Low-pass and outlier rejection of the lane measurement between control periods.
//
// Each 250 ms window gives a lane centre offset c (m, > 0 when the lane centre is left of the
// robot, perpendicular to the rows) and a field angle alpha (rad, rows' direction in the robot
// frame). The robot moves little in one period, and how it moves is known from the command it
// was given: driving s forward changes c by s sin(alpha), turning by dtheta changes alpha by
// -dtheta and leaves c alone (c is measured at the robot centre, the centre of rotation). So the
// filter predicts (c, alpha) from the last command, then moves toward the measurement by a
// fixed gain; a measurement farther than the gate from the prediction (a weed line taken for a
// row, a row end fitted badly) is ignored, unless max_rejects of them come in a row, which
// means the prediction is what is wrong and the filter restarts from the measurement.
#pragma once

#include <limits>
#include <optional>

#include "engrais/navigation/types.hpp"

namespace engrais::navigation {

struct LaneFilterParams {
  bool enabled = true;
  double offset_gain = 0.35;  // weight of a new offset measurement, (0, 1]
  double angle_gain = 0.35;   // weight of a new angle measurement, (0, 1]
  double offset_gate = 0.08;  // m
  double angle_gate = 0.12;   // rad
  int max_rejects = 4;        // consecutive gated measurements before a restart
  // A restart throws the estimate away, so only measurements about as informative as those it
  // was built on count toward one: a gated measurement whose information (the lines' summed
  // offset_weight, see control_inputs.hpp) is below restart_min_information times the running
  // mean of the accepted ones is ignored. Where a row ends ahead of the robot, only a short
  // segment behind it is left, and a line finder may join it to a weed in the lane: ruby on
  // engrais4 seed 4 (lane 2, x = 24 m) fitted the right row 0.19 rad off with 13-135 points far
  // behind the robot (information ~5 % of the lane's usual), the filter restarted on it after
  // four rejects, steered right and crushed the row's last crop. 0 disables.
  double restart_min_information = 0.25;
  double wheel_separation = 0.55;  // m, for the yaw rate of a command
};

struct LaneEstimate {
  double centre = 0.0;  // m
  double angle = 0.0;   // rad
};

class LaneFilter {
 public:
  explicit LaneFilter(LaneFilterParams params = {});

  // Motion since the last update: `command` applied for dt seconds (rim speeds, m/s).
  void predict(const WheelCommand& command, double dt);

  // One measurement (either part may be missing); returns the estimate, nullopt before the
  // first measurement. Non-finite values count as missing. `information`: the measurement's
  // weight for the restart rule (see restart_min_information); NaN = unknown, counts as strong.
  std::optional<LaneEstimate> update(const std::optional<double>& centre,
                                     const std::optional<double>& angle,
                                     double information = std::numeric_limits<double>::quiet_NaN());

  void reset();
  const std::optional<LaneEstimate>& estimate() const { return est_; }
  const LaneFilterParams& params() const { return params_; }
  int rejects() const { return rejects_; }

 private:
  LaneFilterParams params_;
  std::optional<LaneEstimate> est_;
  int rejects_ = 0;
  double information_ = 0.0;  // running mean information of the accepted measurements (0: none)
};

}  // namespace engrais::navigation
