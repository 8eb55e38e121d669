// Whether a point has the next plant of a row beside it: another point between min_gap and
// max_gap away whose direction from it lies within max_angle of `direction` (either way along
// it). A lone weed has none; a row's plants, its last one included, have one. Shared by the
// path check that lets a creeping robot pass weeds and by the obstacle corridor that lets it pass
// a row's plants beside its wheels.
#pragma once

#include <cmath>
#include <cstddef>
#include <numbers>

#include "engrais/geometry/types.hpp"

namespace engrais::geometry {

struct RowNeighbourGaps {
  double min_gap = 0.2;    // m: closer returns may be the same stem
  double max_gap = 1.0;    // m
  double max_angle = 0.3;  // rad
};

// `skip(j)`: points not to count (the point itself, the returns of the same blob).
template <class Skip>
bool has_row_neighbour(const PointSet& points, const Point2& from, double direction,
                       const RowNeighbourGaps& g, Skip skip) {
  for (std::size_t j = 0; j < points.size(); ++j) {
    if (skip(j)) continue;
    const double dx = points[j].x - from.x, dy = points[j].y - from.y;
    if (!std::isfinite(dx) || !std::isfinite(dy)) continue;
    const double gap = std::hypot(dx, dy);
    if (gap < g.min_gap || gap > g.max_gap) continue;
    if (std::abs(std::remainder(std::atan2(dy, dx) - direction, std::numbers::pi)) <= g.max_angle)
      return true;
  }
  return false;
}

}  // namespace engrais::geometry
