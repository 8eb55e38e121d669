#include "engrais/navigation/lane_guidance.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace engrais::navigation {

LaneGuidance::LaneGuidance(LaneGuidanceParams params) : params_(params) {
  if (!(params_.ratio_gain > 0.0) || !(params_.clearance.gain > 0.0) ||
      !(params_.clearance.gain <= 1.0) || !(params_.clearance.reach_inside >= 0.0))
    throw std::invalid_argument(
        "lane guidance: ratio_gain must be positive, clearance gain in (0, 1], reach_inside >= 0");
}

std::optional<double> LaneGuidance::clearance_shift(const Selection& sel, double centre,
                                                    double angle, int motion,
                                                    const geometry::PointSet& points) const {
  const auto& c = params_.clearance;
  if (!c.enabled || points.empty() || !(sel.row_spacing > 0.0)) return std::nullopt;
  const double half_d = 0.5 * sel.row_spacing;
  const double ca = std::cos(angle), sa = std::sin(angle);
  // A plant counts as a row's within `band` of its line, and at most a quarter of the half
  // spacing: in a narrow lane a wider band takes the weeds between the rows for crops. Inside
  // the row it counts down to reach_inside within a centred wheel's edge (see the params).
  const double band = std::min(c.band, 0.25 * half_d);
  const double inner = std::max(band, half_d - (c.wheel_outer - c.reach_inside));
  double inner_left = half_d + band, inner_right = -half_d - band;
  bool left = false, right = false;
  for (const auto& p : points) {
    // Along and across the rows, the latter from the lane centre (> 0 toward the left row).
    const double along = motion * (ca * p.x + sa * p.y);
    const double across = -sa * p.x + ca * p.y - centre;
    if (along < c.near || along > c.far) continue;
    if (across - half_d <= band && half_d - across <= inner) {
      inner_left = std::min(inner_left, across);
      left = true;
    } else if (-across - half_d <= band && half_d + across <= inner) {
      inner_right = std::max(inner_right, across);
      right = true;
    }
  }
  // Limits on the target (from the lane centre) that keep a margin to the innermost plants. A
  // narrow lane cannot leave `margin` on both sides: there at most half the nominal free space
  // (between a centred wheel and the row line) is asked for, or every plant would count as too
  // close and the target would chase the scatter of the innermost ones from side to side.
  const double margin = std::min(c.margin, 0.5 * (half_d - c.wheel_outer));
  const double hi = left ? inner_left - c.wheel_outer - margin : 1e9;
  const double lo = right ? inner_right + c.wheel_outer + margin : -1e9;
  const double target = lo <= hi ? std::clamp(0.0, lo, hi) : 0.5 * (lo + hi);
  return std::clamp(target, -c.max_shift, c.max_shift);
}

std::optional<ControlInputs> LaneGuidance::update(int motion, const Selection& sel,
                                                  const geometry::PointSet& points) {
  if (motion == 0) {
    shift_ = 0.0;
    return std::nullopt;
  }
  const LaneState& est = sel.estimate;
  if (!est.valid || !(sel.row_spacing > 0.0)) return std::nullopt;
  if (const auto s = clearance_shift(sel, est.centre, est.angle, motion, points))
    shift_ += params_.clearance.gain * (*s - shift_);
  const double half_d = 0.5 * sel.row_spacing;
  const double target = est.centre + shift_;
  const auto ratio = lane_ratio(half_d + target, half_d - target);
  if (!ratio) return std::nullopt;
  return ControlInputs{std::clamp(params_.ratio_gain * *ratio, -1.0, 1.0), est.angle};
}

}  // namespace engrais::navigation
