// Lane-following inputs of the fuzzy controller: the lane estimate's lane centre and field
// angle (lane_estimator.hpp, carried by the selection), the target moved for wheel clearance,
// and the ratio gain. Kept apart from the
// state machine so that the FSM only decides *when* to follow a lane, and from the controller so
// that the controller stays the original's (ratio, angle) -> wheels map.
#pragma once

#include <optional>

#include "engrais/geometry/types.hpp"
#include "engrais/navigation/control_inputs.hpp"
#include "engrais/navigation/types.hpp"

namespace engrais::navigation {

// Lane following keeps the wheels clear of the actual plants, not only of the fitted rows:
// the innermost plants of the two lane rows seen between `near` and `far` m ahead (in the
// direction of travel) must stay `margin` beyond the wheels' outer edges (wheel_outer from the
// robot centre). When the lane centre leaves less, the target moves away from the offending plants
// (between both sides' limits, or midway when both are violated), by at most max_shift. Rows
// scattered by +-0.10 m (engrais2) leave the wheels 0.05 m in the worst case; on wide lanes
// (engrais1, engrais3) nothing moves.
struct ClearanceParams {
  bool enabled = true;
  // From the axle, where the wheels are: a plant counts until a wheel is beside it. (A window
  // from 0.5 m let the target return to the centre in the seconds the wheel took to reach the
  // plant, and engrais2's plants 0.1 m inside their row were grazed.)
  double near = 0.0;  // m ahead of the robot centre
  double far = 1.8;   // m
  double band = 0.2;  // m, half-width around a lane row that counts as that row
  // A plant counts as its side's however far it stands inside the row, as long as it is at most
  // this far inside a centred wheel's outer edge: in a narrow lane the innermost plants, the
  // ones a wheel can touch, stand beyond the row's band (scatter, the stem's radius, the
  // estimate's own error), and a band wide enough to hold them would take the weeds between the
  // rows of a wider lane for crops. Deeper than the shift can help it does not count: a plant
  // reaching 2 cm under a centred wheel is still cleared by max_shift less a stem's radius, one
  // reaching further is run over whatever the shift, and what stands there is more often a weed
  // beside the row than a crop. Counted down to 5 cm, such weeds pushed the target toward the
  // other row: on rows 0.9 m apart with +-5 cm scatter and 120 weeds, 18 crops in 10 runs
  // against 3 (and 0 of 10 runs clean against 7).
  double reach_inside = 0.02;  // m
  double wheel_outer = 0.35;   // m, track / 2 + wheel width / 2
  double margin = 0.10;        // m wanted between a wheel's outer edge and a plant centre (at
                               // most half the free space of a centred wheel, see update())
  double max_shift = 0.03;     // m
  double gain = 0.3;           // low-pass weight of a new shift per period, (0, 1]
};

struct LaneGuidanceParams {
  ClearanceParams clearance;
  // Gain on the lane ratio fed to the fuzzy controller (saturated to [-1, 1]; the FLL's terms
  // and rules are unchanged). The rules' ratio response is sized for the original's wide lanes;
  // a lane entered a few centimetres off after a lane change must be centred within the
  // first metre on engrais2's narrow lanes. 1 = the original.
  double ratio_gain = 1.0;
};

class LaneGuidance {
 public:
  explicit LaneGuidance(LaneGuidanceParams params = {});

  // One control period. `motion`: +1 while the FSM follows a lane forward, -1 backward, 0
  // otherwise (the clearance shift then restarts). `points`: the window's plants, robot frame,
  // for the clearance. nullopt when not following, without a lane estimate or when the lane
  // gives no ratio.
  std::optional<ControlInputs> update(int motion, const Selection& sel,
                                      const geometry::PointSet& points);

  const LaneGuidanceParams& params() const { return params_; }

 private:
  std::optional<double> clearance_shift(const Selection& sel, double centre, double angle,
                                        int motion, const geometry::PointSet& points) const;

  LaneGuidanceParams params_;
  double shift_ = 0.0;  // low-passed clearance shift of the target, m
};

}  // namespace engrais::navigation
