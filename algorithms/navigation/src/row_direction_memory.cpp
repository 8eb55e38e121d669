#include "engrais/navigation/row_direction_memory.hpp"

#include <cmath>
#include <stdexcept>

namespace engrais::navigation {

RowDirectionMemory::RowDirectionMemory(RowDirectionMemoryParams params) : params_(params) {
  if (!(params_.duration >= 0.0) || !std::isfinite(params_.duration))
    throw std::invalid_argument("row direction memory: duration must be >= 0 (s)");
}

void RowDirectionMemory::reset() {
  periods_.clear();
  objects_.clear();
}

void RowDirectionMemory::update(double time, const Motion& motion, const geometry::PointSet& points,
                                double object_cell) {
  if (!motion.valid || !std::isfinite(time)) {
    periods_.clear();
  } else {
    // A point p of the previous frame is R(-dyaw) (p - t) in the new one.
    const double c = std::cos(motion.dyaw), s = std::sin(motion.dyaw);
    for (auto& period : periods_)
      for (auto& p : period.points) {
        const double x = p.x - motion.dx, y = p.y - motion.dy;
        p.x = c * x + s * y;
        p.y = -s * x + c * y;
      }
  }
  while (!periods_.empty() &&
         (!(time - periods_.front().time <= params_.duration) || periods_.front().time > time))
    periods_.pop_front();
  periods_.push_back({time, points});
  geometry::PointSet all;
  for (const auto& period : periods_)
    all.insert(all.end(), period.points.begin(), period.points.end());
  objects_ = one_point_per_object(all, object_cell);
}

}  // namespace engrais::navigation
