// Plain geometric types shared by every algorithm library (findlines, fusion, selector, FSM).
// SI units; frames follow the ROS convention: x forward, y left, angles counter-clockwise.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace engrais::geometry {

// A 2-D point; `weight` counts how many raw lidar returns a clustered point stands for.
struct Point2 {
  double x = 0.0;
  double y = 0.0;
  double weight = 1.0;
};

using PointSet = std::vector<Point2>;

// A crop row seen as the line y = slope * x + intercept, with the x extent of its support.
struct Line {
  double slope = 0.0;
  double intercept = 0.0;
  double x_min = 0.0;
  double x_max = 0.0;
  std::size_t support = 0;  // number of (possibly clustered) points that voted for it
  double energy = 0.0;      // algorithm-specific cost; lower is better
  bool predicted = false;   // true when the selector inferred it from the row spacing

  double y_at(double x) const { return slope * x + intercept; }
  // Perpendicular distance from a point to the infinite line.
  double distance_to(const Point2& p) const {
    return std::abs(slope * p.x - p.y + intercept) / std::sqrt(slope * slope + 1.0);
  }
  // Signed lateral offset of the line at x = 0 measured perpendicular to it.
  double perpendicular_offset() const { return intercept / std::sqrt(slope * slope + 1.0); }
};

using LineList = std::vector<Line>;

// A rigid 2-D transform (rotation by `yaw`, then translation), e.g. a lidar mounting pose.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;

  Point2 apply(const Point2& p) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {x + c * p.x - s * p.y, y + s * p.x + c * p.y, p.weight};
  }
};

}  // namespace engrais::geometry
