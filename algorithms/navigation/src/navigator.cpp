#include "engrais/navigation/navigator.hpp"

#include <utility>

namespace engrais::navigation {

Navigator::Navigator(NavigatorParams params, Logger logger)
    : params_(std::move(params)),
      logger_(std::move(logger)),
      tracker_({params_.fusion, params_.selector, params_.estimator, params_.odometry,
                params_.max_message_age}),
      cycle_({{params_.clearance, params_.ratio_gain}, params_.fsm}),
      fuzzy_(params_.fuzzy) {}

void Navigator::log(const std::string& msg) const {
  if (logger_) logger_(msg);
}

std::vector<std::string> Navigator::add_lines(LidarId lidar, double stamp,
                                              const geometry::LineList& lines,
                                              const geometry::PointSet& points) {
  std::vector<std::string> rejected = tracker_.add(lidar, stamp, lines, points);
  for (const auto& why : rejected) log("navigator: rejected " + why);
  rejected_.insert(rejected_.end(), rejected.begin(), rejected.end());
  return rejected;
}

NavOutput Navigator::step(double time, const std::optional<WheelSpeeds>& measured) {
  NavOutput out;
  if (measured) {
    tracker_.add_wheel_speed(Wheel::Left, time, measured->left);
    tracker_.add_wheel_speed(Wheel::Right, time, measured->right);
  }
  out.points = tracker_.close_window(time);
  std::optional<WheelCommand> answer;
  if (const auto ask = cycle_.begin(time, tracker_.selection(), out.points))
    answer = fuzzy_.command(ask->ratio, ask->angle);
  FsmOutput f = cycle_.finish(answer, measured);
  if (!measured) {
    // The command holds until the next step: what the odometry integrates without wheels.
    tracker_.add_wheel_speed(Wheel::Left, time, f.command.left);
    tracker_.add_wheel_speed(Wheel::Right, time, f.command.right);
  }

  out.command = f.command;
  out.transitioned = f.transitioned;
  out.reason = std::move(f.reason);
  out.rejected = std::move(rejected_);
  rejected_.clear();
  out.nav.state = to_string(f.state);
  out.nav.lane = f.lane;
  if (f.inputs) {
    out.nav.ratio = f.inputs->ratio;
    out.nav.angle = f.inputs->angle;
  }
  const Selection& now = tracker_.selection();
  out.nav.track = now.status;
  out.nav.row_spacing = now.row_spacing;
  out.nav.estimate = now.estimate;
  out.nav.lines = now.lines;
  if (out.transitioned) log("navigator: " + out.reason);
  if (!f.warning.empty()) log("navigator: warning: " + f.warning);
  return out;
}

}  // namespace engrais::navigation
