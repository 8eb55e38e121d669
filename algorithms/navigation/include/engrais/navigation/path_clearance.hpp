// Whether the robot may move without a wheel reaching a plant it sees. Used when the lane
// estimate alone is too uncertain to steer between the rows: in the headland, before the first
// plants and across long gaps the robot may still creep on, because the lidars see every plant
// within a few metres and none lies where the wheels are about to go.
#pragma once

#include <optional>

#include "engrais/geometry/types.hpp"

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
};

// Distance along the direction of motion (+1 forward, -1 backward) to the nearest point inside
// the strip of half width wheel_outer + margin, counted from the robot centre; nullopt when the
// strip is empty up to `lookahead`.
std::optional<double> nearest_in_path(const geometry::PointSet& points, int direction,
                                      const PathClearance& c);

// Distance to the nearest point within `radius` of the robot centre (what a spin in place
// sweeps); nullopt when none.
std::optional<double> nearest_within(const geometry::PointSet& points, double radius);

}  // namespace engrais::navigation
