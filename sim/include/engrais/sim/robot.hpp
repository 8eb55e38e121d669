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
  // Longitudinal slip of each wheel: its ground speed is its rim speed times (1 - s), where s is
  // a first-order Gauss-Markov process of its own per wheel: mean slip_mean, stationary standard
  // deviation slip_sigma, correlation time slip_correlation_time (0: a fresh draw every step).
  // Braking and reversing use the same factor, a simplification: the ground always lags the rim.
  double slip_mean = 0.0;
  double slip_sigma = 0.0;
  double slip_correlation_time = 0.0;  // s
  // Each new command is rounded to a multiple of command_resolution (the motor's speed unit,
  // 0: none), then, unless it is a stop, gets additive noise N(0, command_noise_sigma) m/s: the
  // wheel's own speed loop holds the noisy value until the next command.
  double command_resolution = 0.0;  // m/s
  double command_noise_sigma = 0.0;
  // The wheels' measured rim speeds are rounded to a multiple of this (0: exact).
  double odometry_resolution = 0.0;  // m/s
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

  // The noisy copy of the command is drawn here from `noise`, once per command, when
  // command_noise_sigma > 0.
  void set_command(const WheelSpeeds& command, std::mt19937_64* noise = nullptr);
  // Advances by dt: wheel speeds follow the command (first order, acceleration-limited), then the
  // body moves along the arc of the step's constant ground speeds (the rim speeds after slip,
  // whose process is drawn from `slip` when slip is configured).
  void step(double dt, std::mt19937_64* slip = nullptr);

  void reset(const geometry::Pose2& pose);
  const geometry::Pose2& pose() const { return pose_; }
  // Rim speeds: each wheel's angular speed times its radius, what its encoder measures.
  const WheelSpeeds& wheel_speeds() const { return speeds_; }
  // What the wheels report: the rim speeds rounded to odometry_resolution.
  WheelSpeeds measured_speeds() const;
  // Speeds over the ground during the last step; they differ from the rim speeds by the slip.
  const WheelSpeeds& ground_speeds() const { return ground_; }
  const WheelSpeeds& slip() const { return slip_; }
  const WheelSpeeds& command() const { return command_; }
  const RobotParams& params() const { return params_; }

 private:
  RobotParams params_;
  geometry::Pose2 pose_;
  WheelSpeeds command_;
  WheelSpeeds speeds_;
  WheelSpeeds ground_;
  WheelSpeeds slip_;
  bool slip_drawn_ = false;
};

// `value` rounded to the nearest multiple of `resolution`; `value` itself when resolution is 0.
double quantise(double value, double resolution);

}  // namespace engrais::sim
