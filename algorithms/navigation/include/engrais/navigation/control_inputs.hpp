// The fuzzy controller's inputs computed from a selection (reference section 3, fixing D27).
#pragma once

#include <cstddef>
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

// Inverse-variance weights of a fitted row segment, taking its points as `support` samples
// spread evenly over [x_min, x_max] (extent at least min_extent): the slope is known to
// ~ 1 / (n L^2), the offset at the robot centre to ~ (1 + 12 xc^2 / L^2) / n, xc the segment's
// centre. A short segment far ahead (the row end) thus counts little against a long one
// through the robot, and a long row seen by both lidars counts most.
double slope_weight(const geometry::Line& l, double min_extent = 0.3);
double offset_weight(const geometry::Line& l, double min_extent = 0.3);

// Perpendicular offset at the robot of the line running with `slope` through the centre of l's
// fitted segment (l's own offset when the segment reaches the robot's x, or has no extent). A
// row seen only ahead, before its first plants or past its end, carries its own slope error
// times the distance to the robot into its offset; the rows are parallel, so the common slope
// of every row in view, known better than any one row's, extrapolates it with less error.
double offset_with_slope(const geometry::Line& l, double slope);

// Lane centre implied by slot i's line: its offset_with_slope() under the field angle of the
// rows found this cycle, minus the slot's nominal place ((N/2 - 0.5 - i) d) in a lane of
// spacing d. > 0 when the lane centre is left.
double implied_lane_centre(const Selection& sel, std::size_t slot);

// offset_weight()-weighted mean of implied_lane_centre() over the found slots; nullopt when
// none is found or the row spacing is unknown.
std::optional<double> lane_centre(const Selection& sel);

// Sum of offset_weight() over the found slots (the weight behind lane_centre()); 0 when none.
double lane_information(const Selection& sel);

// Sum of slope_weight() over the found slots (the weight behind field_angle()); 0 when none.
double angle_information(const Selection& sel);

// slope_weight()-weighted mean of atan(slope) over the lines found this cycle; nullopt when
// none.
std::optional<double> field_angle(const Selection& sel);

// Ratio and field_angle(). With a known row spacing d the ratio comes from lane_centre(), i.e.
// from every row found this cycle (rows at d/2 + c and d/2 - c), so a lane keeps its centre
// when one or both of its own rows are missing; without d from the centre pair (slots N/2-1,
// N/2, found or predicted). nullopt when no line was found this cycle or the ratio is undefined.
std::optional<ControlInputs> compute_control_inputs(const Selection& sel);

}  // namespace engrais::navigation
