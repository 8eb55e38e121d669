#include "engrais/navigation/fusion_consistency.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "engrais/navigation/control_inputs.hpp"

namespace engrais::navigation {

namespace {

// Huber's weight at k standard deviations: full weight within, falling as 1/|r| beyond.
double huber(double r) {
  constexpr double k = 3.0;
  const double a = std::abs(r);
  return a <= k ? 1.0 : k / a;
}

// Inverse-variance weighted mean of one side of the robot.
struct Side {
  double angle_sum = 0.0, angle_weight = 0.0;
  double offset_sum = 0.0, offset_weight = 0.0;
};

}  // namespace

MountConsistency::MountConsistency(FusionParams fusion, MountCheckParams params)
    : fusion_(std::move(fusion)), params_(params) {
  const auto positive = [](double v) { return v > 0 && std::isfinite(v); };
  if (!positive(params_.distance_constant) || !positive(params_.angle_threshold) ||
      !positive(params_.offset_threshold) || !positive(params_.max_turn_rate) ||
      !positive(params_.point_sigma) || !(params_.min_distance >= 0) ||
      !(params_.persist_distance >= 0) || !(params_.speed_without_odometry >= 0) ||
      !(params_.max_scan_offset >= 0))
    throw std::invalid_argument(
        "mount check: distance_constant, thresholds, max_turn_rate and point_sigma must be "
        "positive; min_distance, persist_distance, speed_without_odometry and max_scan_offset "
        ">= 0");
}

void MountConsistency::add(LidarId lidar, double stamp, const geometry::LineList& lines) {
  if (!std::isfinite(stamp)) return;
  const geometry::Pose2& pose = lidar == LidarId::Front ? fusion_.front_pose : fusion_.back_pose;
  Set set{stamp, {}};
  for (const auto& in : lines) {
    if (!std::isfinite(in.slope) || !std::isfinite(in.intercept) || !std::isfinite(in.x_min) ||
        !std::isfinite(in.x_max) || in.predicted || in.support < params_.min_support)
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
  // Each lidar sees the near face of the stems, which tilts a row's line toward the lidar at
  // short range, by opposite angles for the front and the back lidar and for a row on the left
  // and on the right (about 2 r / 3 m, 13 mrad for 2 cm stems); anything of that kind cancels in
  // the mean of the two sides, which a mount error moves alike.
  Side sides[2];  // right, left
  std::size_t pairs = 0;
  const bool turning = motion.valid && dt > 0 && std::abs(motion.dyaw) > params_.max_turn_rate * dt;
  const double sigma2 = params_.point_sigma * params_.point_sigma;
  const double angle_now = angle_.value(), offset_now = offset_.value();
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
        const geometry::Line& b = back->lines[best];
        const double da = fa - std::atan(b.slope);
        const double dof = fo - b.perpendicular_offset();
        // The two fits' variances: a slope's is 12 sigma^2 / (n L^2), an offset's at the
        // centre sigma^2 (1 + 12 xc^2 / L^2) / n.
        const double var_angle = 12.0 * sigma2 * (1.0 / slope_weight(f) + 1.0 / slope_weight(b));
        const double var_offset = sigma2 * (1.0 / offset_weight(f) + 1.0 / offset_weight(b));
        const double wa = huber((da - angle_now) / std::sqrt(var_angle)) / var_angle;
        const double wo = huber((dof - offset_now) / std::sqrt(var_offset)) / var_offset;
        Side& s = sides[fo > 0 ? 1 : 0];
        s.angle_sum += wa * da;
        s.angle_weight += wa;
        s.offset_sum += wo * dof;
        s.offset_weight += wo;
        ++pairs;
      }
    }
  }
  sets_[0].clear();
  sets_[1].clear();
  state_.pairs = pairs;
  const Side& right = sides[0];
  const Side& left = sides[1];
  if (left.angle_weight > 0 && right.angle_weight > 0 && left.offset_weight > 0 &&
      right.offset_weight > 0 && dt > 0) {
    // Evidence grows with the stems driven past, not with the time spent beside them.
    const double d = motion.valid ? std::abs(motion.dx) : dt * params_.speed_without_odometry;
    const double forget = std::exp(-d / params_.distance_constant);
    // The mean of the two sides, with the variance of a mean of two.
    const auto both = [](double sl, double wl, double sr, double wr, Average& into, double d,
                         double forget) {
      const double w = 4.0 / (1.0 / wl + 1.0 / wr);
      into.sum = forget * into.sum + d * w * 0.5 * (sl / wl + sr / wr);
      into.weight = forget * into.weight + d * w;
    };
    both(left.angle_sum, left.angle_weight, right.angle_sum, right.angle_weight, angle_, d, forget);
    both(left.offset_sum, left.offset_weight, right.offset_sum, right.offset_weight, offset_, d,
         forget);
    state_.observed += dt;
    state_.distance += d;
    state_.angle = angle_.value();
    state_.offset = offset_.value();
    state_.valid = state_.distance >= params_.min_distance;
    // Beyond counts before the average is valid too: a lane that ends just as it becomes valid
    // leaves it beyond a threshold for the last metres, which is the persistence asked for.
    const bool beyond = std::abs(state_.angle) > params_.angle_threshold ||
                        std::abs(state_.offset) > params_.offset_threshold;
    beyond_ = beyond ? beyond_ + d : 0.0;
    state_.exceeded = state_.valid && beyond && beyond_ >= params_.persist_distance;
  }
  return state_;
}

}  // namespace engrais::navigation
