#include "engrais/navigation/row_tracker.hpp"

#include <cmath>
#include <utility>

#include "engrais/navigation/control_inputs.hpp"

namespace engrais::navigation {

RowTracker::RowTracker(RowTrackerParams params)
    : params_(std::move(params)),
      fusion_(params_.fusion),
      selector_(params_.selector),
      estimator_(params_.estimator),
      odometry_(params_.odometry) {
  selection_ = selector_.selection();
}

std::vector<std::string> RowTracker::add(LidarId lidar, double stamp,
                                         const geometry::LineList& lines,
                                         const geometry::PointSet& points) {
  const char* name = lidar == LidarId::Front ? "front" : "back";
  std::vector<std::string> rejected;
  if (!std::isfinite(stamp))
    rejected = {std::string(name) + " message: non-finite stamp, dropped"};
  else if (last_close_ && stamp < *last_close_ - params_.max_message_age)
    rejected = {std::string(name) + " message: stale stamp " + std::to_string(stamp) +
                " s, dropped"};
  else
    rejected = fusion_.add(lidar, lines, points).rejected;
  rejected_ += rejected.size();
  return rejected;
}

geometry::PointSet RowTracker::close_window(double time, bool still) {
  FusedWindow window = fusion_.take();
  motion_ = odometry_.advance_to(time);
  if (still && !motion_.valid) {
    motion_ = Motion{};
    motion_.valid = true;
  }
  const bool was_initialised = selector_.initialised();
  selector_.update(window.lines, motion_, window.points);
  selection_ = selector_.selection();
  update_ = LaneUpdate::None;
  if (selector_.initialised()) {
    if (was_initialised) estimator_.predict(motion_);
    if (selection_.found_count > 0 && selection_.row_spacing > 0.0)
      update_ = estimator_.correct(lane_centre(selection_), field_angle(selection_),
                                   lane_information(selection_), angle_information(selection_));
    const LaneState e = estimator_.state();
    if (e.valid && params_.realign_after_missed > 0 &&
        selection_.missed_cycles >= static_cast<std::size_t>(params_.realign_after_missed)) {
      selector_.realign(e.centre, e.angle);
      selection_ = selector_.selection();
    }
    const double d = selection_.row_spacing;
    if (e.valid && d > 0.0 && std::abs(e.centre) > params_.reindex_fraction * d)
      shift_lanes(static_cast<int>(-std::lround(e.centre / d)));
  } else {
    estimator_.reset();
    lane_index_ = 0;
  }
  selection_.estimate = estimator_.state();
  selection_.lane_index = lane_index_;
  selection_.rejected_inputs = rejected_;
  rejected_ = 0;
  last_close_ = time;
  return std::move(window.points);
}

void RowTracker::shift_lanes(int lanes) {
  selector_.shift_lanes(lanes);
  estimator_.shift_lanes(lanes, selector_.selection().row_spacing);
  lane_index_ += lanes;
  selection_ = selector_.selection();
  selection_.estimate = estimator_.state();
  selection_.lane_index = lane_index_;
}

}  // namespace engrais::navigation
