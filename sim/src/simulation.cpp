#include "engrais/sim/simulation.hpp"

#include <limits>
#include <stdexcept>

namespace engrais::sim {

Simulation::Simulation(Field field, SimulationParams params)
    : Simulation(std::make_shared<const Field>(std::move(field)), std::move(params)) {}

Simulation::Simulation(std::shared_ptr<const Field> field, SimulationParams params)
    : field_(std::move(field)),
      params_(std::move(params)),
      index_(*field_),
      robot_(params_.robot, params_.start) {
  if (!(params_.physics_rate_hz >= 200.0)) {
    throw std::invalid_argument("SimulationParams.physics_rate_hz must be >= 200");
  }
  if (!(params_.wheel_status_rate_hz > 0.0)) {
    throw std::invalid_argument("SimulationParams.wheel_status_rate_hz must be positive");
  }
  const MountError& error = params_.mount_error;
  if (!(error.offset >= 0.0) || !(error.yaw >= 0.0)) {
    throw std::invalid_argument("SimulationParams.mount_error offset/yaw must be >= 0");
  }
  dt_ = 1.0 / params_.physics_rate_hz;
  // Engines are drawn in a fixed order, the older ones first, so that a world without the
  // newer effects gets the same draws as before they existed.
  std::mt19937_64 master(params_.seed);
  robot_rng_.seed(master());
  for (std::size_t i = 0; i < params_.lidars.size(); ++i) lidar_rngs_.emplace_back(master());
  slip_rng_.seed(master());
  for (std::size_t i = 0; i < params_.lidars.size(); ++i) dropout_rngs_.emplace_back(master());
  std::mt19937_64 mount_rng(master());
  for (LidarParams p : params_.lidars) {
    if (error.offset > 0.0 || error.yaw > 0.0) {
      std::uniform_real_distribution<double> unit(-1.0, 1.0);
      p.mount.x += error.offset * unit(mount_rng);
      p.mount.y += error.offset * unit(mount_rng);
      p.mount.yaw += error.yaw * unit(mount_rng);
    }
    lidars_.emplace_back(p);
  }
  shapes_ = sim::obstacle_shapes(field_->obstacles, 0.0);
  scans_.resize(lidars_.size());
  scans_done_.assign(lidars_.size(), 0);
}

void Simulation::set_command(const WheelSpeeds& command) {
  robot_.set_command(command, &robot_rng_);
}

void Simulation::step() {
  robot_.step(dt_, &slip_rng_);
  ++tick_;
  const double t = time();
  const geometry::Pose2& pose = robot_.pose();
  if (!field_->obstacles.empty()) shapes_ = sim::obstacle_shapes(field_->obstacles, t);
  // Events are due at k / rate; comparing against the tick time avoids accumulating drift.
  constexpr double kSlack = 1e-9;
  fired_.clear();
  for (std::size_t i = 0; i < lidars_.size(); ++i) {
    if (t + kSlack >= static_cast<double>(scans_done_[i]) / lidars_[i].params().rate_hz) {
      lidars_[i].scan(index_, pose, t, &lidar_rngs_[i], scans_[i], &dropout_rngs_[i],
                      shapes_.empty() ? nullptr : &shapes_);
      ++scans_done_[i];
      fired_.push_back(i);
    }
  }
  status_fired_ = t + kSlack >= static_cast<double>(statuses_done_) / params_.wheel_status_rate_hz;
  if (status_fired_) {
    status_ = robot_.measured_speeds();
    ++statuses_done_;
  }
}

void Simulation::run(const ScriptedDriver& driver, double t_end,
                     const std::function<void(const Simulation&)>& after_step) {
  WheelSpeeds last{std::numeric_limits<double>::quiet_NaN(), 0.0};
  while (time() < t_end - 1e-12) {
    const WheelSpeeds c = driver.command_at(time());
    // Re-sending an unchanged command would redraw its noise every step.
    if (c.left != last.left || c.right != last.right) {
      set_command(c);
      last = c;
    }
    step();
    if (after_step) after_step(*this);
  }
}

}  // namespace engrais::sim
