// The whole navigation in one object, stepped once per control period (250 ms): RowTracker
// (fusion + selector), ControlCycle (lane guidance + FSM) and the fuzzy controller, composed
// exactly as the graph's engrais::RowSelector, engrais::RowFsm and engrais::FuzzyController
// components compose them over topics. For algorithm tests and tools that need no transport.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engrais/navigation/control_cycle.hpp"
#include "engrais/navigation/fsm.hpp"
#include "engrais/navigation/fusion.hpp"
#include "engrais/navigation/fuzzy_controller.hpp"
#include "engrais/navigation/lane_estimator.hpp"
#include "engrais/navigation/lane_guidance.hpp"
#include "engrais/navigation/row_tracker.hpp"
#include "engrais/navigation/selector.hpp"
#include "engrais/navigation/types.hpp"

namespace engrais::navigation {

struct NavigatorParams {
  FusionParams fusion;
  SelectorParams selector;
  FuzzyParams fuzzy;  // fll_path is required
  FsmParams fsm;
  LaneEstimatorParams estimator;
  OdometryParams odometry;
  ClearanceParams clearance;
  double ratio_gain = 1.0;  // see LaneGuidanceParams
  double period = 0.25;     // s, control period
  // Messages stamped more than this before the window being closed are dropped as stale.
  double max_message_age = 0.5;  // s
};

struct NavState {
  std::string state;  // FSM state name
  std::size_t lane = 0;
  std::optional<double> ratio;
  std::optional<double> angle;  // rad
  LaneState estimate;
  TrackStatus track = TrackStatus::Initialising;
  double row_spacing = 0.0;
  std::vector<SelectedLine> lines;  // the N selected lines, robot frame
};

struct NavOutput {
  WheelCommand command;  // m/s
  NavState nav;
  bool transitioned = false;
  std::string reason;                 // transition or hold reason, empty otherwise
  std::vector<std::string> rejected;  // inputs dropped since the previous step, with why
  geometry::PointSet points;          // the window's fused points, robot frame
};

class Navigator {
 public:
  using Logger = std::function<void(std::string_view)>;

  explicit Navigator(NavigatorParams params, Logger logger = {});

  // One lidar message (lines and points in that lidar's frame). Returns the reasons of what
  // was rejected (non-finite values, stale stamp); empty when everything was accepted.
  std::vector<std::string> add_lines(LidarId lidar, double stamp, const geometry::LineList& lines,
                                     const geometry::PointSet& points = {});

  // Closes the window at `time` (s): fuse, select, step the FSM. `measured`: the wheels' rim
  // speeds now, for the odometry and the stop states; without them the odometry integrates
  // the commands this navigator gave.
  NavOutput step(double time, const std::optional<WheelSpeeds>& measured = std::nullopt);

  const Selector& selector() const { return tracker_.selector(); }
  const StateMachine& fsm() const { return cycle_.fsm(); }
  const NavigatorParams& params() const { return params_; }

 private:
  void log(const std::string& msg) const;

  NavigatorParams params_;
  Logger logger_;
  RowTracker tracker_;
  ControlCycle cycle_;
  FuzzyController fuzzy_;
  std::vector<std::string> rejected_;
};

}  // namespace engrais::navigation
