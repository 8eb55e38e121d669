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

#include <optional>

#include "engrais/navigation/types.hpp"

namespace engrais::navigation {

struct LaneFilterParams {
  bool enabled = true;
  double offset_gain = 0.35;       // weight of a new offset measurement, (0, 1]
  double angle_gain = 0.35;        // weight of a new angle measurement, (0, 1]
  double offset_gate = 0.08;       // m
  double angle_gate = 0.12;        // rad
  int max_rejects = 4;             // consecutive gated measurements before a restart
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
  // first measurement. Non-finite values count as missing.
  std::optional<LaneEstimate> update(const std::optional<double>& centre,
                                     const std::optional<double>& angle);

  void reset();
  const std::optional<LaneEstimate>& estimate() const { return est_; }
  const LaneFilterParams& params() const { return params_; }
  int rejects() const { return rejects_; }

 private:
  LaneFilterParams params_;
  std::optional<LaneEstimate> est_;
  int rejects_ = 0;
};

}  // namespace engrais::navigation
