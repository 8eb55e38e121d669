// Centre-of-mass clustering of the one-point variants (seed section 2.4).
#pragma once

#include <span>

#include "engrais/geometry/types.hpp"

namespace engrais::findlines {

// Walks the points in scan order and merges each point into the running cluster while it lies
// closer than `epsilon` to the previous (raw) point, as the seed defines it; the cluster becomes
// its weighted centroid and its weight the sum of the weights. `out` is cleared first.
void cluster_center_of_mass(std::span<const geometry::Point2> points, double epsilon,
                            geometry::PointSet& out);
geometry::PointSet cluster_center_of_mass(std::span<const geometry::Point2> points, double epsilon);

}  // namespace engrais::findlines
