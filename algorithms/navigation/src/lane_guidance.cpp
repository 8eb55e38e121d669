#include "engrais/navigation/lane_guidance.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace engrais::navigation {

LaneGuidance::LaneGuidance(LaneGuidanceParams params)
    : params_(params), filter_(params_.lane_filter) {
  if (!(params_.ratio_gain > 0.0) || !(params_.clearance.gain > 0.0) ||
      !(params_.clearance.gain <= 1.0))
    throw std::invalid_argument(
        "lane guidance: ratio_gain must be positive, clearance gain in (0, 1]");
}

std::optional<double> LaneGuidance::clearance_shift(const Selection& sel, double centre,
                                                    double angle, int motion,
                                                    const geometry::PointSet& points) const {
  const auto& c = params_.clearance;
  if (!c.enabled || points.empty() || !(sel.row_spacing > 0.0)) return std::nullopt;
  const double half_d = 0.5 * sel.row_spacing;
  const double ca = std::cos(angle), sa = std::sin(angle);
  double inner_left = half_d + c.band, inner_right = -half_d - c.band;
  bool left = false, right = false;
  for (const auto& p : points) {
    // Along and across the rows, the latter from the lane centre (> 0 toward the left row).
    const double along = motion * (ca * p.x + sa * p.y);
    const double across = -sa * p.x + ca * p.y - centre;
    if (along < c.near || along > c.far) continue;
    if (std::abs(across - half_d) <= c.band) {
      inner_left = std::min(inner_left, across);
      left = true;
    } else if (std::abs(across + half_d) <= c.band) {
      inner_right = std::max(inner_right, across);
      right = true;
    }
  }
  // Limits on the target (from the lane centre) that keep `margin` to the innermost plants.
  const double hi = left ? inner_left - c.wheel_outer - c.margin : 1e9;
  const double lo = right ? inner_right + c.wheel_outer + c.margin : -1e9;
  const double target = lo <= hi ? std::clamp(0.0, lo, hi) : 0.5 * (lo + hi);
  return std::clamp(target, -c.max_shift, c.max_shift);
}

std::optional<ControlInputs> LaneGuidance::update(double time, int motion, const Selection& sel,
                                                  const geometry::PointSet& points,
                                                  const WheelCommand& last_command) {
  std::optional<ControlInputs> lane;
  if (motion != 0) {
    if (last_time_) filter_.predict(last_command, time - *last_time_);
    const auto est = filter_.update(lane_centre(sel), field_angle(sel), lane_information(sel));
    const double half_d = 0.5 * sel.row_spacing;
    if (est && sel.row_spacing > 0.0) {
      if (const auto s = clearance_shift(sel, est->centre, est->angle, motion, points))
        shift_ += params_.clearance.gain * (*s - shift_);
      const double target = est->centre + shift_;
      if (const auto ratio = lane_ratio(half_d + target, half_d - target))
        lane = ControlInputs{std::clamp(params_.ratio_gain * *ratio, -1.0, 1.0), est->angle};
    }
  } else {
    filter_.reset();
    shift_ = 0.0;
  }
  last_time_ = time;
  return lane;
}

}  // namespace engrais::navigation
