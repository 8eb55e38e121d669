// The differential-drive robot of the original project, integrated exactly per step.
#pragma once

#include <random>

#include "engrais/geometry/types.hpp"

namespace engrais::sim {

struct RobotParams {
  double wheel_radius = 0.22;    // m; the contact strip is 2 * radius long
  double wheel_width = 0.15;     // m; contact strip width
  double track = 0.55;           // m, wheel centre to wheel centre
  double body_length = 1.1;      // m
  double body_width = 0.4;       // m
  double max_wheel_accel = 2.0;  // m/s^2 per wheel rim; <= 0 disables the limit
  double time_constant = 0.05;   // s, first-order wheel response; 0 = immediate
  double max_wheel_speed = 2.0;  // m/s, commands are clamped to +-this
  // Per-step multiplicative slip on each wheel's ground speed, N(0, slip_sigma); and additive
  // noise on each new command, N(0, command_noise_sigma) m/s. Both 0 by default.
  double slip_sigma = 0.0;
  double command_noise_sigma = 0.0;
};

// Linear rim speeds in m/s; positive drives forward.
struct WheelSpeeds {
  double left = 0.0;
  double right = 0.0;
};

// Pose after driving the unicycle (v, omega) for dt from `start`, along the exact arc.
geometry::Pose2 integrate_arc(const geometry::Pose2& start, double v, double omega, double dt);

// Wraps an angle into (-pi, pi].
double wrap_angle(double a);

class DiffDriveRobot {
 public:
  explicit DiffDriveRobot(RobotParams params = {}, geometry::Pose2 start = {});

  // The noisy copy of the command is drawn here, once per command, when command_noise_sigma > 0.
  void set_command(const WheelSpeeds& command, std::mt19937_64* rng = nullptr);
  // Advances by dt: wheel speeds follow the command (first order, acceleration-limited), then the
  // body moves along the arc of the step's constant wheel speeds.
  void step(double dt, std::mt19937_64* rng = nullptr);

  void reset(const geometry::Pose2& pose);
  const geometry::Pose2& pose() const { return pose_; }
  const WheelSpeeds& wheel_speeds() const { return speeds_; }
  const WheelSpeeds& command() const { return command_; }
  const RobotParams& params() const { return params_; }

 private:
  RobotParams params_;
  geometry::Pose2 pose_;
  WheelSpeeds command_;
  WheelSpeeds speeds_;
};

}  // namespace engrais::sim
