#include "engrais/findlines/clustering.hpp"

#include <cmath>
#include <numbers>

namespace engrais::findlines {

void push_to_stem_centres(std::span<const geometry::Point2> points, double stem_radius,
                          geometry::PointSet& out) {
  out.clear();
  const double push = std::numbers::pi / 4.0 * stem_radius;
  for (const auto& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    const double r = std::hypot(p.x, p.y);
    const double k = r > 0.0 ? 1.0 + push / r : 1.0;
    out.push_back({p.x * k, p.y * k, p.weight});
  }
}

void cluster_center_of_mass(std::span<const geometry::Point2> points, double epsilon,
                            geometry::PointSet& out) {
  out.clear();
  if (points.empty()) return;
  const double eps2 = epsilon * epsilon;
  double sx = 0.0, sy = 0.0, sw = 0.0;
  const auto flush = [&] {
    if (sw > 0.0) out.push_back({sx / sw, sy / sw, sw});
    sx = sy = sw = 0.0;
  };
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (i > 0) {
      const double dx = p.x - points[i - 1].x, dy = p.y - points[i - 1].y;
      if (dx * dx + dy * dy >= eps2) flush();
    }
    // A zero or negative weight would make the centroid meaningless; count such a point once.
    const double w = p.weight > 0.0 ? p.weight : 1.0;
    sx += w * p.x;
    sy += w * p.y;
    sw += w;
  }
  flush();
}

geometry::PointSet cluster_center_of_mass(std::span<const geometry::Point2> points,
                                          double epsilon) {
  geometry::PointSet out;
  out.reserve(points.size());
  cluster_center_of_mass(points, epsilon, out);
  return out;
}

}  // namespace engrais::findlines
