#include "engrais/navigation/control_cycle.hpp"

#include <stdexcept>
#include <utility>

namespace engrais::navigation {

ControlCycle::ControlCycle(ControlCycleParams params)
    : guidance_(params.guidance), fsm_(std::move(params.fsm)) {}

std::optional<ControlInputs> ControlCycle::begin(double time, Selection sel,
                                                 geometry::PointSet points) {
  if (pending_) throw std::logic_error("control cycle: begin() before the last finish()");
  Period p{time, std::move(sel), std::move(points), std::nullopt};
  p.lane = guidance_.update(fsm_.lane_motion(), p.selection, p.points);
  auto request = fsm_.controller_inputs(p.selection, p.lane);
  pending_ = std::move(p);
  return request;
}

FsmOutput ControlCycle::finish(const std::optional<WheelCommand>& controller,
                               const std::optional<WheelSpeeds>& measured) {
  if (!pending_) throw std::logic_error("control cycle: finish() without begin()");
  const Period p = std::move(*pending_);
  pending_.reset();
  FsmOutput out = fsm_.step(p.time, p.selection, p.selection.row_spacing, controller, measured,
                            p.lane, &p.points);
  return out;
}

}  // namespace engrais::navigation
