#include "engrais/navigation/navigator.hpp"

#include <cmath>
#include <utility>

namespace engrais::navigation {

Navigator::Navigator(NavigatorParams params, Logger logger)
    : params_(std::move(params)),
      logger_(std::move(logger)),
      fusion_(params_.fusion),
      selector_(params_.selector),
      fsm_(params_.fsm, FuzzyController(params_.fuzzy)) {}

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

NavOutput Navigator::step(double time, const std::optional<WheelSpeeds>& measured) {
  NavOutput out;
  FusedWindow window = fusion_.take();
  const Selection& sel = selector_.update(window.lines);
  FsmOutput f = fsm_.step(time, sel, sel.row_spacing, measured);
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
