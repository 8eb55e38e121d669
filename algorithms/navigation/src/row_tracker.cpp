#include "engrais/navigation/row_tracker.hpp"

#include <cmath>
#include <utility>

namespace engrais::navigation {

RowTracker::RowTracker(RowTrackerParams params)
    : params_(std::move(params)), fusion_(params_.fusion), selector_(params_.selector) {}

std::vector<std::string> RowTracker::add(LidarId lidar, double stamp,
                                         const geometry::LineList& lines,
                                         const geometry::PointSet& points) {
  const char* name = lidar == LidarId::Front ? "front" : "back";
  if (!std::isfinite(stamp)) return {std::string(name) + " message: non-finite stamp, dropped"};
  if (last_close_ && stamp < *last_close_ - params_.max_message_age)
    return {std::string(name) + " message: stale stamp " + std::to_string(stamp) + " s, dropped"};
  return fusion_.add(lidar, lines, points).rejected;
}

geometry::PointSet RowTracker::close_window(double time) {
  FusedWindow window = fusion_.take();
  selector_.update(window.lines);
  last_close_ = time;
  return std::move(window.points);
}

}  // namespace engrais::navigation
