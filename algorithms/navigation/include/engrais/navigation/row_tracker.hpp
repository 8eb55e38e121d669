// Both lidars' lines and points fused over one control period, then row selection and
// prediction: the robot-frame picture of the rows that the state machine steers by.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engrais/geometry/types.hpp"
#include "engrais/navigation/fusion.hpp"
#include "engrais/navigation/lane_estimator.hpp"
#include "engrais/navigation/odometry.hpp"
#include "engrais/navigation/selector.hpp"
#include "engrais/navigation/types.hpp"

namespace engrais::navigation {

struct RowTrackerParams {
  FusionParams fusion;
  SelectorParams selector;
  LaneEstimatorParams estimator;
  OdometryParams odometry;
  // The lane the robot stands in changes when the estimate puts it more than reindex_fraction
  // of a row spacing from the lane's centre (a little beyond the row between them, so that the
  // robot straddling a row does not flip between lanes).
  double reindex_fraction = 0.6;
  // After this many periods in a row without any row found, the selector's predicted rows are
  // re-seated on the lane estimate. Both carry the rows on the same odometry, but the selector
  // also takes lines the estimate gates out: after a headland turn it had locked onto a line of
  // row ends 0.65 rad across the rows, its slots then too steep for the lane's rows ever to
  // match them again (the matching tolerates 0.3 of slope), and the robot, its estimate right
  // but never corrected, stood at the rows' start until it gave up. A row the estimate expects
  // is then matched where the estimate expects it. 0 disables.
  int realign_after_missed = 4;  // periods
  // Messages stamped more than this before the last window closed are dropped as stale.
  double max_message_age = 0.5;  // s
};

class RowTracker {
 public:
  explicit RowTracker(RowTrackerParams params = {});

  // One lidar message (lines and points in that lidar's frame). Returns the reasons of what
  // was rejected (non-finite values, stale stamp); empty when everything was accepted.
  std::vector<std::string> add(LidarId lidar, double stamp, const geometry::LineList& lines,
                               const geometry::PointSet& points = {});
  // A lidar message that the caller rejected before add() (one of no lidar of the robot):
  // counted in the window's rejected inputs all the same.
  void count_rejected() { ++rejected_; }

  // One wheel's measured rim speed (m/s) at `stamp` (s), for the odometry; false when it was
  // not finite (and ignored).
  bool add_wheel_speed(Wheel wheel, double stamp, double speed) {
    return odometry_.add(wheel, stamp, speed);
  }

  // Closes the window at `time` (s): the robot's motion since the last window from the
  // odometry, then fusion, selection and the lane estimate. Returns the window's fused points
  // (robot frame); the selection (with the estimate) is selection(). `still`: the robot is known
  // to be standing still, so a window without odometry is taken as no motion rather than as an
  // unknown one (which makes the lane estimate less certain and the held rows lost).
  geometry::PointSet close_window(double time, bool still = false);

  // The robot has moved `lanes` lanes (see Selector::shift_lanes); close_window() does it by
  // itself as the estimate crosses lanes.
  void shift_lanes(int lanes);

  const Selection& selection() const { return selection_; }
  // The motion used by the last close_window().
  const Motion& last_motion() const { return motion_; }
  LaneUpdate last_update() const { return update_; }
  const Selector& selector() const { return selector_; }
  const RowTrackerParams& params() const { return params_; }

 private:
  RowTrackerParams params_;
  LineFusion fusion_;
  Selector selector_;
  LaneEstimator estimator_;
  WheelOdometry odometry_;
  Selection selection_;
  Motion motion_;
  LaneUpdate update_ = LaneUpdate::None;
  std::optional<double> last_close_;
  long lane_index_ = 0;
  std::size_t rejected_ = 0;  // in the open window
};

}  // namespace engrais::navigation
