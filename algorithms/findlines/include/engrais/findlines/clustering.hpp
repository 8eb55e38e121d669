// What every extractor does to a scan first: the stem-radius correction, and for the one-point
// variants the centre-of-mass clustering (docs/design/findlines.md, section 5).
#pragma once

#include <span>

#include "engrais/geometry/types.hpp"

namespace engrais::findlines {

// A lidar sees the near surface of a stem: each finite return is pushed away from the sensor
// along its ray by pi/4 * stem_radius (Params::stem_radius), non-finite returns are dropped.
// Needs the points in the sensor frame. `out` is cleared first.
void push_to_stem_centres(std::span<const geometry::Point2> points, double stem_radius,
                          geometry::PointSet& out);

// Walks the points in scan order and merges each point into the running cluster while it lies
// closer than `epsilon` to the previous (raw) point (equation (5) of the design document, with
// the previous point in place of the cluster's first); the cluster becomes
// its weighted centroid and its weight the sum of the weights. `out` is cleared first.
void cluster_center_of_mass(std::span<const geometry::Point2> points, double epsilon,
                            geometry::PointSet& out);
geometry::PointSet cluster_center_of_mass(std::span<const geometry::Point2> points, double epsilon);

}  // namespace engrais::findlines
