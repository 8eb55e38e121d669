// Both lidars' lines and points fused over one control period, then row selection and
// prediction: the robot-frame picture of the rows that the state machine steers by.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engrais/geometry/types.hpp"
#include "engrais/navigation/fusion.hpp"
#include "engrais/navigation/selector.hpp"
#include "engrais/navigation/types.hpp"

namespace engrais::navigation {

struct RowTrackerParams {
  FusionParams fusion;
  SelectorParams selector;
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

  // Closes the window at `time` (s): fuses it and updates the selection. Returns the window's
  // fused points (robot frame); the selection is selection().
  geometry::PointSet close_window(double time);

  // The robot has moved `lanes` lanes (see Selector::shift_lanes).
  void shift_lanes(int lanes) { selector_.shift_lanes(lanes); }

  const Selection& selection() const { return selector_.selection(); }
  const Selector& selector() const { return selector_; }
  const RowTrackerParams& params() const { return params_; }

 private:
  RowTrackerParams params_;
  LineFusion fusion_;
  Selector selector_;
  std::optional<double> last_close_;
};

}  // namespace engrais::navigation
