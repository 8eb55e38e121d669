#include "engrais/sim/robot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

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

DiffDriveRobot::DiffDriveRobot(RobotParams params, geometry::Pose2 start)
    : params_(params), pose_(start) {
  if (!(params_.track > 0.0)) throw std::invalid_argument("RobotParams.track must be positive");
  if (!(params_.time_constant >= 0.0)) {
    throw std::invalid_argument("RobotParams.time_constant must be >= 0");
  }
  if (!(params_.slip_sigma >= 0.0) || !(params_.command_noise_sigma >= 0.0)) {
    throw std::invalid_argument("RobotParams.slip_sigma/command_noise_sigma must be >= 0");
  }
}

void DiffDriveRobot::reset(const geometry::Pose2& pose) {
  pose_ = pose;
  command_ = {};
  speeds_ = {};
}

void DiffDriveRobot::set_command(const WheelSpeeds& command, std::mt19937_64* rng) {
  command_ = command;
  if (rng != nullptr && params_.command_noise_sigma > 0.0) {
    std::normal_distribution<double> noise(0.0, params_.command_noise_sigma);
    command_.left += noise(*rng);
    command_.right += noise(*rng);
  }
  const double vmax = params_.max_wheel_speed;
  if (vmax > 0.0) {
    command_.left = std::clamp(command_.left, -vmax, vmax);
    command_.right = std::clamp(command_.right, -vmax, vmax);
  }
}

void DiffDriveRobot::step(double dt, std::mt19937_64* rng) {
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

  double left = speeds_.left, right = speeds_.right;
  if (rng != nullptr && params_.slip_sigma > 0.0) {
    std::normal_distribution<double> slip(0.0, params_.slip_sigma);
    left *= 1.0 + slip(*rng);
    right *= 1.0 + slip(*rng);
  }
  pose_ = integrate_arc(pose_, 0.5 * (left + right), (right - left) / params_.track, dt);
}

}  // namespace engrais::sim
