#include "engrais/navigation/path_clearance.hpp"

#include <cmath>

#include "engrais/geometry/row_neighbour.hpp"

namespace engrais::navigation {

bool on_a_row(const geometry::PointSet& points, std::size_t i, double row_direction,
              const PathClearance& c) {
  return geometry::has_row_neighbour(points, points[i], row_direction,
                                     {c.min_row_gap, c.row_gap, c.row_angle},
                                     [i](std::size_t j) { return j == i; });
}

std::optional<double> nearest_in_path(const geometry::PointSet& points, int direction,
                                      const PathClearance& c, std::optional<double> row_direction,
                                      const RowBands* bands) {
  const auto has_its_row = [&](const geometry::Point2& p) {
    if (!bands) return true;
    return bands->plants(p) >= c.min_row_plants &&
           static_cast<double>(bands->support(p)) >=
               c.row_share * static_cast<double>(bands->peak());
  };
  const double half_width = c.wheel_outer + c.margin;
  std::optional<double> nearest;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    const double ahead = direction >= 0 ? p.x : -p.x;
    // Points beside the wheels (ahead <= 0 but within the strip) would be touched by the wheels
    // now; the strip starts at the axle, which carries the wheels.
    if (ahead < 0.0 || ahead > c.lookahead || std::abs(p.y) > half_width) continue;
    if (nearest && ahead >= *nearest) continue;
    if (row_direction && !(on_a_row(points, i, *row_direction, c) && has_its_row(p))) continue;
    nearest = ahead;
  }
  return nearest;
}

std::optional<double> nearest_within(const geometry::PointSet& points, double radius) {
  std::optional<double> nearest;
  for (const auto& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    const double r = std::hypot(p.x, p.y);
    if (r > radius) continue;
    if (!nearest || r < *nearest) nearest = r;
  }
  return nearest;
}

}  // namespace engrais::navigation
