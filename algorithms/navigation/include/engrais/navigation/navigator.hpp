// Closed-loop facade: fusion + selector + fuzzy controller + FSM, stepped once per control
// period (250 ms), so that a component only has to move messages in and out.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engrais/navigation/fsm.hpp"
#include "engrais/navigation/fusion.hpp"
#include "engrais/navigation/fuzzy_controller.hpp"
#include "engrais/navigation/lane_filter.hpp"
#include "engrais/navigation/selector.hpp"
#include "engrais/navigation/types.hpp"

namespace engrais::navigation {

// Lane following keeps the wheels clear of the actual plants, not only of the fitted rows:
// the innermost plants of the two lane rows seen between `near` and `far` m ahead (in the
// direction of travel; the wheels reach them a few seconds later) must stay `margin` beyond the
// wheels' outer edges (wheel_outer from the robot centre). When the lane centre leaves less,
// the target moves away from the offending plants (between both sides' limits, or midway when
// both are violated), by at most max_shift. Rows scattered by +-0.10 m (engrais2) leave the
// wheels 0.05 m in the worst case; on wide lanes (engrais1, engrais3) nothing moves.
struct ClearanceParams {
  bool enabled = true;
  double near = 0.5;          // m ahead of the robot centre
  double far = 1.8;           // m
  double band = 0.2;          // m, half-width around a lane row that counts as that row
  double wheel_outer = 0.35;  // m, track / 2 + wheel width / 2
  double margin = 0.10;       // m wanted between a wheel's outer edge and a plant centre
  double max_shift = 0.03;    // m
  double gain = 0.3;          // low-pass weight of a new shift per period, (0, 1]
};

struct NavigatorParams {
  FusionParams fusion;
  SelectorParams selector;
  FuzzyParams fuzzy;  // fll_path is required
  FsmParams fsm;
  LaneFilterParams lane_filter;
  ClearanceParams clearance;
  // Gain on the lane ratio fed to the fuzzy controller (saturated to [-1, 1]; the FLL's terms
  // and rules are unchanged). The rules' ratio response is sized for the original's wide lanes;
  // a lane entered a few centimetres off after a lane change must be centred within the
  // first metre on engrais2's narrow lanes. 1 = the original.
  double ratio_gain = 1.0;
  double period = 0.25;  // s, control period
  // Messages stamped more than this before the window being closed are dropped as stale.
  double max_message_age = 0.5;  // s
};

struct NavState {
  std::string state;  // FSM state name
  std::size_t lane = 0;
  std::optional<double> ratio;
  std::optional<double> angle;  // rad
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

  // Closes the window at `time` (s): fuse, select, step the FSM.
  NavOutput step(double time, const std::optional<WheelSpeeds>& measured = std::nullopt);

  const Selector& selector() const { return selector_; }
  const StateMachine& fsm() const { return fsm_; }
  const NavigatorParams& params() const { return params_; }

 private:
  void log(const std::string& msg) const;
  std::optional<double> clearance_shift(const Selection& sel, double centre, double angle,
                                        int motion, const geometry::PointSet& points) const;

  NavigatorParams params_;
  Logger logger_;
  LineFusion fusion_;
  Selector selector_;
  StateMachine fsm_;
  LaneFilter filter_;
  WheelCommand last_command_;
  double shift_ = 0.0;  // low-passed clearance shift of the target, m
  std::optional<double> last_step_;
  std::vector<std::string> rejected_;
};

}  // namespace engrais::navigation
