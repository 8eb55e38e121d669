#include "engrais/sim/robot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace engrais::sim {

double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

geometry::Pose2 integrate_arc(const geometry::Pose2& start, double v, double omega, double dt) {
  const double dyaw = omega * dt;
  geometry::Pose2 end = start;
  if (std::abs(dyaw) < 1e-9) {
    // Second-order expansion of the arc; the exact formula divides by omega.
    const double mid = start.yaw + 0.5 * dyaw;
    end.x += v * dt * std::cos(mid);
    end.y += v * dt * std::sin(mid);
  } else {
    const double radius = v / omega;
    end.x += radius * (std::sin(start.yaw + dyaw) - std::sin(start.yaw));
    end.y -= radius * (std::cos(start.yaw + dyaw) - std::cos(start.yaw));
  }
  end.yaw = wrap_angle(start.yaw + dyaw);
  return end;
}

double quantise(double value, double resolution) {
  return resolution > 0.0 ? std::round(value / resolution) * resolution : value;
}

DiffDriveRobot::DiffDriveRobot(RobotParams params, geometry::Pose2 start)
    : params_(params), pose_(start) {
  if (!(params_.track > 0.0)) throw std::invalid_argument("RobotParams.track must be positive");
  if (!(params_.time_constant >= 0.0)) {
    throw std::invalid_argument("RobotParams.time_constant must be >= 0");
  }
  const auto non_negative = [](double value, const char* name) {
    if (!(value >= 0.0) || !std::isfinite(value)) {
      throw std::invalid_argument(std::string("RobotParams.") + name + " must be >= 0");
    }
  };
  non_negative(params_.slip_sigma, "slip_sigma");
  non_negative(params_.slip_correlation_time, "slip_correlation_time");
  non_negative(params_.command_noise_sigma, "command_noise_sigma");
  non_negative(params_.command_resolution, "command_resolution");
  non_negative(params_.odometry_resolution, "odometry_resolution");
  if (!(params_.slip_mean > -1.0 && params_.slip_mean < 1.0)) {
    throw std::invalid_argument("RobotParams.slip_mean must be in (-1, 1)");
  }
}

WheelSpeeds DiffDriveRobot::measured_speeds() const {
  return {quantise(speeds_.left, params_.odometry_resolution),
          quantise(speeds_.right, params_.odometry_resolution)};
}

void DiffDriveRobot::reset(const geometry::Pose2& pose) {
  pose_ = pose;
  command_ = {};
  speeds_ = {};
  ground_ = {};
}

void DiffDriveRobot::set_command(const WheelSpeeds& command, std::mt19937_64* noise) {
  command_ = {quantise(command.left, params_.command_resolution),
              quantise(command.right, params_.command_resolution)};
  if (noise != nullptr && params_.command_noise_sigma > 0.0) {
    // A wheel told to stop holds still (the motor brakes at zero speed); both errors are drawn
    // anyway so that the draws do not depend on the commands.
    std::normal_distribution<double> error(0.0, params_.command_noise_sigma);
    const double left = error(*noise), right = error(*noise);
    if (command_.left != 0.0) command_.left += left;
    if (command_.right != 0.0) command_.right += right;
  }
  const double vmax = params_.max_wheel_speed;
  if (vmax > 0.0) {
    command_.left = std::clamp(command_.left, -vmax, vmax);
    command_.right = std::clamp(command_.right, -vmax, vmax);
  }
}

void DiffDriveRobot::step(double dt, std::mt19937_64* slip) {
  if (!(dt > 0.0)) throw std::invalid_argument("DiffDriveRobot::step: dt must be positive");
  const double gain =
      params_.time_constant > 0.0 ? 1.0 - std::exp(-dt / params_.time_constant) : 1.0;
  const double max_dv = params_.max_wheel_accel > 0.0 ? params_.max_wheel_accel * dt
                                                      : std::numeric_limits<double>::infinity();
  const auto follow = [&](double speed, double target) {
    return speed + std::clamp((target - speed) * gain, -max_dv, max_dv);
  };
  speeds_.left = follow(speeds_.left, command_.left);
  speeds_.right = follow(speeds_.right, command_.right);

  if (slip != nullptr && params_.slip_sigma > 0.0) {
    std::normal_distribution<double> unit(0.0, 1.0);
    const double mean = params_.slip_mean, sigma = params_.slip_sigma;
    if (!slip_drawn_) {  // the process starts in its stationary distribution
      slip_.left = mean + sigma * unit(*slip);
      slip_.right = mean + sigma * unit(*slip);
      slip_drawn_ = true;
    } else {
      const double tau = params_.slip_correlation_time;
      const double keep = tau > 0.0 ? std::exp(-dt / tau) : 0.0;
      const double fresh = sigma * std::sqrt(1.0 - keep * keep);
      slip_.left = mean + keep * (slip_.left - mean) + fresh * unit(*slip);
      slip_.right = mean + keep * (slip_.right - mean) + fresh * unit(*slip);
    }
  } else {
    slip_ = {params_.slip_mean, params_.slip_mean};
  }
  ground_ = {speeds_.left * (1.0 - slip_.left), speeds_.right * (1.0 - slip_.right)};
  const double left = ground_.left, right = ground_.right;
  pose_ = integrate_arc(pose_, 0.5 * (left + right), (right - left) / params_.track, dt);
}

}  // namespace engrais::sim
