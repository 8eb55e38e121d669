#include "engrais/sim/scoring.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace engrais::sim {

std::size_t Score::lanes_driven_count() const {
  return static_cast<std::size_t>(std::count(lanes_driven.begin(), lanes_driven.end(), true));
}

Scorer::Scorer(const Field& field, const PlantIndex& index, const RobotParams& robot,
               ScoringParams params)
    : layout_(field.layout),
      index_(&index),
      robot_(robot),
      params_(params),
      is_crushed_(index.plants().size(), false),
      lanes_driven_(static_cast<std::size_t>(field.layout.lane_count()), false) {
  reach_ = std::hypot(robot_.wheel_radius, 0.5 * (robot_.track + robot_.wheel_width));
}

bool wheel_reaches(const RobotParams& robot, const geometry::Pose2& pose, double x, double y,
                   double radius, double clearance) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double half_len = robot.wheel_radius, half_w = 0.5 * robot.wheel_width;
  const double dx = x - pose.x, dy = y - pose.y;
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  const double reach = radius + clearance;
  for (const double side : {-0.5 * robot.track, 0.5 * robot.track}) {
    // Distance from the stem centre to the wheel's contact rectangle.
    const double qx = std::max(std::abs(lx) - half_len, 0.0);
    const double qy = std::max(std::abs(ly - side) - half_w, 0.0);
    if (qx * qx + qy * qy < reach * reach) return true;
  }
  return false;
}

void Scorer::check_crush(double t, const geometry::Pose2& pose) {
  index_->query(pose.x, pose.y, reach_, candidates_);
  for (const std::size_t i : candidates_) {
    const Plant& p = index_->plants()[i];
    if (p.kind != PlantKind::crop || is_crushed_[i]) continue;
    if (wheel_reaches(robot_, pose, p.x, p.y, p.radius)) {
      is_crushed_[i] = true;
      crushed_.push_back({i, p.x, p.y, t});
    }
  }
}

void Scorer::track_lanes(const geometry::Pose2& pose) {
  const int lane = layout_.lane_at(pose.x, pose.y);
  const bool in_lane = lane >= 0;
  if (!in_lane || lane != stint_lane_) {
    stint_lane_ = in_lane ? lane : -1;
    stint_min_x_ = stint_max_x_ = pose.x;
  }
  if (!in_lane) return;
  stint_min_x_ = std::min(stint_min_x_, pose.x);
  stint_max_x_ = std::max(stint_max_x_, pose.x);
  const bool lines = layout_.has_lines();
  const auto k = static_cast<std::size_t>(lane);
  const double x_start = lines ? layout_.lane_lines[k].x_start : layout_.crop_x_min;
  const double x_end = lines ? layout_.lane_lines[k].x_end : layout_.crop_x_max;
  if (stint_min_x_ <= x_start + params_.lane_end_margin &&
      stint_max_x_ >= x_end - params_.lane_end_margin) {
    lanes_driven_[k] = true;
  }
  if (pose.x >= x_start + params_.mse_end_margin && pose.x <= x_end - params_.mse_end_margin) {
    const double e = lines ? layout_.lane_lines[k].centre.distance_to(pose.x, pose.y)
                           : pose.y - layout_.lane_y(lane);
    sq_sum_ += e * e;
    ++sq_count_;
  }
}

void Scorer::update(double t, const geometry::Pose2& pose) {
  if (!started_) {
    check_crush(t, pose);
  } else {
    // Subdivide so that no point of a wheel strip moves more than crush_sample_step between
    // checks; the stems (0.02 m) and strips (0.15 x 0.44 m) are far larger than that.
    const double dyaw = wrap_angle(pose.yaw - last_pose_.yaw);
    const double motion =
        std::hypot(pose.x - last_pose_.x, pose.y - last_pose_.y) + std::abs(dyaw) * reach_;
    const int n = std::max(1, static_cast<int>(std::ceil(motion / params_.crush_sample_step)));
    for (int j = 1; j <= n; ++j) {
      const double f = static_cast<double>(j) / n;
      const geometry::Pose2 q{last_pose_.x + f * (pose.x - last_pose_.x),
                              last_pose_.y + f * (pose.y - last_pose_.y),
                              last_pose_.yaw + f * dyaw};
      check_crush(last_t_ + f * (t - last_t_), q);
    }
  }
  track_lanes(pose);
  started_ = true;
  last_t_ = t;
  last_pose_ = pose;
}

Score Scorer::score() const {
  Score s;
  s.crushed = crushed_;
  s.lanes_driven = lanes_driven_;
  s.mse_samples = sq_count_;
  s.mse = sq_count_ > 0 ? sq_sum_ / static_cast<double>(sq_count_)
                        : std::numeric_limits<double>::quiet_NaN();
  s.success =
      crushed_.empty() && !lanes_driven_.empty() && s.lanes_driven_count() == lanes_driven_.size();
  return s;
}

}  // namespace engrais::sim
