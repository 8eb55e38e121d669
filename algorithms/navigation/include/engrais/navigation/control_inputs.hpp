// The fuzzy controller's inputs computed from a selection (reference section 3, fixing D27).
#pragma once

#include <optional>

#include "engrais/navigation/types.hpp"

namespace engrais::navigation {

struct ControlInputs {
  double ratio = 0.0;  // -1 robot above the left row, 0 centred, +1 above the right row
  double angle = 0.0;  // rad, atan of the rows' slope in the robot frame (> 0: robot yawed right)
};

// The original's ratio on signed perpendicular distances: `left` from the robot to the left
// row (> 0 when the row is on the left), `right` to the right row (> 0 when on the right).
// A row on the wrong side saturates the ratio; nullopt when both are (crossed rows).
std::optional<double> lane_ratio(double left, double right);

// Support-weighted mean of atan(slope) over the lines found this cycle; nullopt when none.
std::optional<double> field_angle(const Selection& sel);

// Ratio from the centre pair (slots N/2-1, N/2, found or predicted) and field_angle();
// nullopt when the selection holds no line found this cycle or the ratio is undefined.
std::optional<ControlInputs> compute_control_inputs(const Selection& sel);

}  // namespace engrais::navigation
