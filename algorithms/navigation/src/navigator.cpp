#include "engrais/navigation/navigator.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace engrais::navigation {

Navigator::Navigator(NavigatorParams params, Logger logger)
    : params_(std::move(params)),
      logger_(std::move(logger)),
      fusion_(params_.fusion),
      selector_(params_.selector),
      fsm_(params_.fsm, FuzzyController(params_.fuzzy)),
      filter_(params_.lane_filter) {}

void Navigator::log(const std::string& msg) const {
  if (logger_) logger_(msg);
}

std::vector<std::string> Navigator::add_lines(LidarId lidar, double stamp,
                                              const geometry::LineList& lines,
                                              const geometry::PointSet& points) {
  std::vector<std::string> rejected;
  const char* name = lidar == LidarId::Front ? "front" : "back";
  if (!std::isfinite(stamp)) {
    rejected.push_back(std::string(name) + " message: non-finite stamp, dropped");
  } else if (last_step_ && stamp < *last_step_ - params_.max_message_age) {
    rejected.push_back(std::string(name) + " message: stale stamp " + std::to_string(stamp) +
                       " s, dropped");
  } else {
    auto r = fusion_.add(lidar, lines, points);
    rejected = std::move(r.rejected);
  }
  for (const auto& why : rejected) log("navigator: rejected " + why);
  rejected_.insert(rejected_.end(), rejected.begin(), rejected.end());
  return rejected;
}

std::optional<double> Navigator::clearance_shift(const Selection& sel, double centre, double angle,
                                                 int motion,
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

NavOutput Navigator::step(double time, const std::optional<WheelSpeeds>& measured) {
  NavOutput out;
  FusedWindow window = fusion_.take();
  const Selection& sel = selector_.update(window.lines);
  // Lane following acts on the filtered lane estimate; any other state restarts the filter, so
  // a lane is always entered from a fresh measurement.
  std::optional<ControlInputs> lane;
  const bool following = fsm_.state() == FsmState::Forward || fsm_.state() == FsmState::Backward;
  if (following) {
    if (last_step_) filter_.predict(last_command_, time - *last_step_);
    const auto centre = lane_centre(sel);
    const auto est = filter_.update(centre, field_angle(sel));
    const double half_d = 0.5 * sel.row_spacing;
    if (est && sel.row_spacing > 0.0) {
      const int motion = fsm_.state() == FsmState::Forward ? +1 : -1;
      if (const auto s = clearance_shift(sel, est->centre, est->angle, motion, window.points))
        shift_ += params_.clearance.gain * (*s - shift_);
      const double target = est->centre + shift_;
      if (const auto ratio = lane_ratio(half_d + target, half_d - target))
        lane = ControlInputs{std::clamp(params_.ratio_gain * *ratio, -1.0, 1.0), est->angle};
    }
  } else {
    filter_.reset();
    shift_ = 0.0;
  }
  FsmOutput f = fsm_.step(time, sel, sel.row_spacing, measured, lane, &window.points);
  last_command_ = f.command;
  if (f.lane_shift != 0) selector_.shift_lanes(f.lane_shift);

  out.command = f.command;
  out.transitioned = f.transitioned;
  out.reason = std::move(f.reason);
  out.rejected = std::move(rejected_);
  rejected_.clear();
  out.points = std::move(window.points);
  out.nav.state = to_string(f.state);
  out.nav.lane = f.lane;
  if (f.inputs) {
    out.nav.ratio = f.inputs->ratio;
    out.nav.angle = f.inputs->angle;
  }
  const Selection& now = selector_.selection();
  out.nav.track = now.status;
  out.nav.row_spacing = now.row_spacing;
  out.nav.lines = now.lines;
  if (out.transitioned) log("navigator: " + out.reason);
  last_step_ = time;
  return out;
}

}  // namespace engrais::navigation
