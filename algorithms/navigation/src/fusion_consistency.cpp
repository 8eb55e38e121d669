#include "engrais/navigation/fusion_consistency.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace engrais::navigation {

namespace {

double median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

MountConsistency::MountConsistency(FusionParams fusion, MountCheckParams params)
    : fusion_(std::move(fusion)), params_(params) {
  if (!(params_.time_constant > 0) || !(params_.angle_threshold > 0) ||
      !(params_.offset_threshold > 0) || !(params_.max_turn_rate > 0) ||
      !(params_.max_scan_offset >= 0))
    throw std::invalid_argument(
        "mount check: time_constant, thresholds and max_turn_rate must be positive");
}

void MountConsistency::add(LidarId lidar, double stamp, const geometry::LineList& lines) {
  if (!std::isfinite(stamp)) return;
  const geometry::Pose2& pose = lidar == LidarId::Front ? fusion_.front_pose : fusion_.back_pose;
  Set set{stamp, {}};
  for (const auto& in : lines) {
    if (!std::isfinite(in.slope) || !std::isfinite(in.intercept) || !std::isfinite(in.x_min) ||
        !std::isfinite(in.x_max))
      continue;
    geometry::Line robot;
    if (!LineFusion::transform(pose, in, fusion_.max_abs_slope, robot)) continue;
    if (std::abs(std::atan(robot.slope)) > params_.max_row_angle) continue;
    if (robot.x_max - robot.x_min < params_.min_extent) continue;
    set.lines.push_back(robot);
  }
  sets_[static_cast<int>(lidar)].push_back(std::move(set));
}

const MountCheck& MountConsistency::close_window(double time, const Motion& motion) {
  const double dt = closed_once_ ? std::max(0.0, time - last_close_) : 0.0;
  last_close_ = time;
  closed_once_ = true;
  // Angles per side of the robot: each lidar sees the near face of the stems, which tilts a row's
  // line toward the lidar at short range, by opposite angles for the front and the back lidar
  // and for a row on the left and on the right (about 2 r / 3 m, 13 mrad for 2 cm stems). Only
  // the mean of the two sides is free of it.
  std::vector<double> left, right, offsets;
  const bool turning = motion.valid && dt > 0 && std::abs(motion.dyaw) > params_.max_turn_rate * dt;
  if (!turning) {
    for (const Set& front : sets_[0]) {
      // The back set nearest in time.
      const Set* back = nullptr;
      double best_dt = params_.max_scan_offset;
      for (const Set& b : sets_[1]) {
        const double d = std::abs(b.stamp - front.stamp);
        if (d <= best_dt) {
          best_dt = d;
          back = &b;
        }
      }
      if (!back) continue;
      std::vector<char> used(back->lines.size(), 0);
      for (const auto& f : front.lines) {
        std::size_t best = back->lines.size();
        double best_cost = std::numeric_limits<double>::infinity();
        const double fa = std::atan(f.slope), fo = f.perpendicular_offset();
        for (std::size_t k = 0; k < back->lines.size(); ++k) {
          if (used[k]) continue;
          const double da = std::abs(fa - std::atan(back->lines[k].slope));
          const double dof = std::abs(fo - back->lines[k].perpendicular_offset());
          if (da > params_.gate_angle || dof > params_.gate_offset) continue;
          const double cost = da / params_.gate_angle + dof / params_.gate_offset;
          if (cost < best_cost) {
            best_cost = cost;
            best = k;
          }
        }
        if (best == back->lines.size()) continue;
        used[best] = 1;
        (fo > 0 ? left : right).push_back(fa - std::atan(back->lines[best].slope));
        offsets.push_back(fo - back->lines[best].perpendicular_offset());
      }
    }
  }
  sets_[0].clear();
  sets_[1].clear();
  state_.pairs = offsets.size();
  if (!left.empty() && !right.empty() && dt > 0) {
    // Medians: a weed line paired with a row now and then does not move them.
    const double a = 0.5 * (median(left) + median(right)), o = median(offsets);
    if (state_.observed == 0.0) {
      state_.angle = a;
      state_.offset = o;
    } else {
      const double gain = 1.0 - std::exp(-dt / params_.time_constant);
      state_.angle += gain * (a - state_.angle);
      state_.offset += gain * (o - state_.offset);
    }
    state_.observed += dt;
  }
  state_.valid = state_.observed >= params_.time_constant;
  state_.exceeded = state_.valid && (std::abs(state_.angle) > params_.angle_threshold ||
                                     std::abs(state_.offset) > params_.offset_threshold);
  return state_;
}

}  // namespace engrais::navigation
