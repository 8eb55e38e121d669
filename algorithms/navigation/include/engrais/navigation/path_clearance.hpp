// Whether the robot may move without a wheel reaching a plant it sees. Used when the lane
// estimate alone is too uncertain to steer between the rows: in the headland, before the first
// plants and across long gaps the robot may still creep on, because the lidars see every plant
// within a few metres and none lies where the wheels are about to go.
#pragma once

#include <cstddef>
#include <optional>

#include "engrais/geometry/types.hpp"
#include "engrais/navigation/row_direction.hpp"

namespace engrais::navigation {

struct PathClearance {
  // The wheels' outer edges lie wheel_outer from the robot centre; margin is kept beyond them
  // for the plants' leaves and the lidar's noise.
  double wheel_outer = 0.35;  // m
  double margin = 0.05;       // m
  // How far ahead of the robot centre, in the direction of motion, the strip must be empty:
  // the body's half length (0.55 m), over which the lidars see little, and a few control
  // periods at creeping speed. Short enough that a robot stopped by it may still spin in
  // place (the entry's 0.5 m keep-out) to line up with the rows.
  double lookahead = 0.6;  // m
  // With the rows' direction known, only plants that belong to a row count: a point with another
  // plant between min_row_gap and row_gap from it in the rows' direction (to within row_angle).
  // A lone weed, in the headland or in a lane, has none; the last plant of a row has the one
  // before it. Plants of a row stand 0.1-0.9 m apart, with sowing scatter and the estimate's own
  // angle error. Returns closer than min_row_gap may be the same plant: a period's window holds
  // about ten scans of each lidar, and their range noise spreads one stem over 10 cm; a row
  // with plants closer than that still has others within row_gap.
  double min_row_gap = 0.2;  // m
  double row_gap = 1.0;      // m
  double row_angle = 0.3;    // rad
  // Where many weeds stand, two of them often line up within row_gap and row_angle (at one weed
  // per square metre, one in three has such a neighbour), and a weed before the rows would hold
  // the robot for good. Given the rows' bands (the objects seen over a few periods), a plant
  // also needs its row: at least min_row_plants plants, itself included, within row_band of
  // the line through it along the rows, and at least row_share of the objects the best-filled
  // line in view holds. A row in view shows three plants or more even 0.9 m apart; a weed between
  // the rows has the few weeds that happen to line up with it. row_band takes the sowing scatter
  // (up to 7 cm) and the direction's error over a few metres.
  std::size_t min_row_plants = 3;
  double row_share = 0.3;
  double row_band = 0.1;  // m, half width
};

// Distance along the direction of motion (+1 forward, -1 backward) to the nearest point inside
// the strip of half width wheel_outer + margin, counted from the robot centre; nullopt when the
// strip is empty up to `lookahead`.
// `row_direction`, when given: the rows' direction in the robot frame (rad); points that do
// not belong to a row are then ignored. `bands`, when given with it (built along that
// direction), also asks of a row's plant that its line holds a row (see row_share).
std::optional<double> nearest_in_path(const geometry::PointSet& points, int direction,
                                      const PathClearance& c,
                                      std::optional<double> row_direction = std::nullopt,
                                      const RowBands* bands = nullptr);

// Whether points[i] has a neighbour along `row_direction` (see PathClearance::row_gap).
bool on_a_row(const geometry::PointSet& points, std::size_t i, double row_direction,
              const PathClearance& c);

// Distance to the nearest point within `radius` of the robot centre (what a spin in place
// sweeps); nullopt when none.
std::optional<double> nearest_within(const geometry::PointSet& points, double radius);

}  // namespace engrais::navigation
