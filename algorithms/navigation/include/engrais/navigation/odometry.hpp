// Wheel odometry: the robot's own motion between two control periods, integrated from the
// measured rim speeds of its two wheels (or, without them, from what the wheels were told).
// Navigation needs it wherever the rows leave the lidars' view (holes, sparse crops, the
// headland): the rows seen last are carried along with the robot's motion instead of being held
// where they were, and the lane estimate knows how much it drifts meanwhile.
#pragma once

#include <cmath>
#include <cstddef>
#include <deque>
#include <optional>

namespace engrais::navigation {

// A planar motion expressed in the robot frame at its start: translation (dx forward, dy left)
// then rotation dyaw. `distance` is the path length of the robot centre, `valid` false when the
// motion is not known (no or stale wheel readings): it is then zero and must not be trusted.
struct Motion {
  double dx = 0.0;
  double dy = 0.0;
  double dyaw = 0.0;
  double distance = 0.0;
  bool valid = false;
};

// Composition: `a` followed by `b` (b expressed in the frame reached after a).
Motion compose(const Motion& a, const Motion& b);

// The motion of `dt` s at constant rim speeds `left` and `right` (m/s), along its exact arc.
Motion arc_motion(double left, double right, double dt, double wheel_separation);

// A line's perpendicular offset `centre` (robot frame, rows at `angle`) seen after the robot
// moved by m's translation: c' = c + sin(angle) dx - cos(angle) dy (the turn changes the angle,
// angle' = angle - dyaw, not the offset).
inline double offset_after(double centre, double angle, const Motion& m) {
  return centre + std::sin(angle) * m.dx - std::cos(angle) * m.dy;
}

struct OdometryParams {
  double wheel_separation = 0.55;  // m, between the two contact points
  // A wheel reading older than this when it is used stands for an unknown speed: the status
  // arrives every few tens of milliseconds, so a gap this long is a dead link, not a slow one.
  double max_reading_age = 0.5;  // s
};

enum class Wheel { Left = 0, Right = 1 };

// Integrates piecewise-constant rim speeds (each reading holds until the next one of the same
// wheel) along exact arcs. Readings may arrive late; they are applied in stamp order from the
// time the integration has reached.
class WheelOdometry {
 public:
  explicit WheelOdometry(OdometryParams params = {});

  // A measured (or commanded) rim speed, m/s, stamped in seconds on the caller's clock.
  // Returns false (and ignores it) when a value is not finite.
  bool add(Wheel wheel, double stamp, double speed);

  // Motion from the previous call (or the first reading) to `time`. Invalid until both wheels
  // have reported, and while either reading is older than max_reading_age.
  Motion advance_to(double time);

  void reset();
  const OdometryParams& params() const { return params_; }

 private:
  struct Reading {
    Wheel wheel;
    double stamp;
    double speed;
  };
  void integrate(double until, Motion& m);

  OdometryParams params_;
  std::deque<Reading> pending_;
  std::optional<double> now_;  // time the integration has reached
  std::optional<double> speed_[2];
  double stamp_[2] = {0.0, 0.0};
};

}  // namespace engrais::navigation
