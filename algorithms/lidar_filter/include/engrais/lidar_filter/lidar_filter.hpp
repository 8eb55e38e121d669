// The robot's lidar filter (docs/design/navigation.md, section 6): a box and an annulus, combined
// by union or intersection, applied to the points of a planar scan in the sensor frame.
#pragma once

#include <limits>
#include <span>

#include "engrais/geometry/types.hpp"

namespace engrais::lidar_filter {

inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

// Closed interval [min, max]; either end may be infinite. The default covers the whole axis.
struct Interval {
  double min = -kUnbounded;
  double max = kUnbounded;

  bool contains(double v) const { return v >= min && v <= max; }
  bool unbounded() const { return min == -kUnbounded && max == kUnbounded; }
};

enum class Combination {
  kUnion,         // kept when inside the box OR inside the annulus
  kIntersection,  // kept when inside the box AND inside the annulus
};

struct Config {
  Interval x;  // box, m
  Interval y;  // box, m
  Interval r;  // annulus: distance to the sensor, m
  Combination combination = Combination::kIntersection;

  // Throws std::invalid_argument naming the interval ("x", "y" or "r") when it is inverted or
  // has a NaN bound.
  void validate() const;
};

// The geometry of a sensor_msgs/LaserScan: beam i has angle angle_min + i * angle_increment.
struct ScanView {
  std::span<const float> ranges;
  double angle_min = 0.0;
  double angle_increment = 0.0;
  double range_min = 0.0;
  double range_max = kUnbounded;
};

// Converts a scan to points, dropping NaN, infinite and out-of-[range_min, range_max] ranges.
// Throws std::invalid_argument when the scan's own fields are inconsistent.
geometry::PointSet scan_to_points(const ScanView& scan);

class LidarFilter {
 public:
  explicit LidarFilter(const Config& config);  // validates

  const Config& config() const { return config_; }
  bool keeps(const geometry::Point2& p) const;

  geometry::PointSet filter(const ScanView& scan) const;
  // Same, reusing `out`'s storage (cleared first) so a node can filter without allocating.
  void filter(const ScanView& scan, geometry::PointSet& out) const;
  geometry::PointSet filter(std::span<const geometry::Point2> points) const;

 private:
  Config config_;
};

}  // namespace engrais::lidar_filter
