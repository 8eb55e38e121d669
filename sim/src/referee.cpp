#include "engrais/sim/referee.hpp"

#include <stdexcept>

#include "engrais/sim/simulation.hpp"

namespace engrais::sim {

Referee::Referee(Field field, RefereeParams params)
    : Referee(std::make_shared<const Field>(std::move(field)), std::move(params)) {}

Referee::Referee(std::shared_ptr<const Field> field, RefereeParams params)
    : field_(std::move(field)),
      params_(std::move(params)),
      index_(*field_),
      scorer_(*field_, index_, params_.robot, params_.scoring) {
  if (!(params_.trajectory_rate_hz > 0.0)) {
    throw std::invalid_argument("RefereeParams.trajectory_rate_hz must be positive");
  }
  const RobotParams& r = params_.robot;
  footprint_ = {0.5 * r.body_length, 0.5 * r.body_width, r.wheel_radius, 0.5 * r.wheel_width,
                0.5 * r.track};
  touched_.assign(field_->obstacles.size(), false);
}

void Referee::observe(double t, const geometry::Pose2& pose) {
  time_ = t;
  scorer_.update(t, pose);
  if (!started_) {
    started_ = true;
    last_sample_ = {t, pose.x, pose.y, pose.yaw};
    if (params_.keep_trajectory) trajectory_.push_back(last_sample_);
    samples_done_ = 1;
    sample_fired_ = true;
    return;
  }
  if (!field_->obstacles.empty()) {
    // The body moves a millimetre per step at the robot's speeds: no subdivision needed.
    const long hit = touched_obstacle(obstacle_shapes(field_->obstacles, t), pose, footprint_);
    if (hit >= 0 && !touched_[static_cast<std::size_t>(hit)]) {
      touched_[static_cast<std::size_t>(hit)] = true;
      contacts_.push_back({static_cast<std::size_t>(hit), t, pose.x, pose.y});
    }
  }
  // Samples are due at k / rate; comparing against the step's time avoids accumulating drift.
  constexpr double kSlack = 1e-9;
  sample_fired_ = t + kSlack >= static_cast<double>(samples_done_) / params_.trajectory_rate_hz;
  if (sample_fired_) {
    last_sample_ = {t, pose.x, pose.y, pose.yaw};
    if (params_.keep_trajectory) trajectory_.push_back(last_sample_);
    ++samples_done_;
  }
}

Score Referee::score() const {
  Score s = scorer_.score();
  s.obstacle_contacts = contacts_;
  if (!contacts_.empty()) s.success = false;
  return s;
}

void run_refereed(Simulation& simulation, const ScriptedDriver& driver, double t_end,
                  Referee& referee) {
  if (!referee.started()) referee.observe(simulation.time(), simulation.pose());
  simulation.run(driver, t_end,
                 [&referee](const Simulation& s) { referee.observe(s.time(), s.pose()); });
}

}  // namespace engrais::sim
