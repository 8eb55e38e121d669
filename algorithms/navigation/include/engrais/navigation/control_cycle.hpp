// The state machine's side of one control period, split where the lane-following controller
// answers: begin() takes the period's selection and returns what the controller must be asked
// (nullopt: nothing this period), finish() takes the controller's answer and steps the FSM.
// The split lets the fuzzy controller be a component of its own, even on another board; the
// lane guidance (filter, clearance, ratio gain) is here because it follows the FSM's state.
#pragma once

#include <optional>

#include "engrais/geometry/types.hpp"
#include "engrais/navigation/control_inputs.hpp"
#include "engrais/navigation/fsm.hpp"
#include "engrais/navigation/lane_guidance.hpp"
#include "engrais/navigation/types.hpp"

namespace engrais::navigation {

struct ControlCycleParams {
  LaneGuidanceParams guidance;
  FsmParams fsm;
};

class ControlCycle {
 public:
  explicit ControlCycle(ControlCycleParams params = {});

  // Opens the period closed at `time` (s) with its selection and fused points (robot frame).
  // Throws std::logic_error when the previous period was not finished.
  std::optional<ControlInputs> begin(double time, Selection sel, geometry::PointSet points);

  // Steps the FSM with the controller's answer to begin() (nullopt when it gave none or was
  // not asked). Throws std::logic_error without a begin().
  FsmOutput finish(const std::optional<WheelCommand>& controller,
                   const std::optional<WheelSpeeds>& measured = std::nullopt);

  bool pending() const { return pending_.has_value(); }
  // The time passed to the pending begin(); only meaningful while pending().
  double pending_time() const { return pending_ ? pending_->time : 0.0; }
  const StateMachine& fsm() const { return fsm_; }

 private:
  struct Period {
    double time = 0.0;
    Selection selection;
    geometry::PointSet points;
    std::optional<ControlInputs> lane;  // LaneGuidance's inputs, when following a lane
  };

  LaneGuidance guidance_;
  StateMachine fsm_;
  std::optional<Period> pending_;
};

}  // namespace engrais::navigation
