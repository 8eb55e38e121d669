#include "engrais/lidar_filter/lidar_filter.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace engrais::lidar_filter {
namespace {

void check_interval(const Interval& interval, const char* name) {
  if (std::isnan(interval.min) || std::isnan(interval.max)) {
    throw std::invalid_argument(std::string("lidar_filter: interval '") + name +
                                "' has a NaN bound");
  }
  if (interval.min > interval.max) {
    std::ostringstream msg;
    msg << "lidar_filter: interval '" << name << "' is inverted (min " << interval.min << " > max "
        << interval.max << ")";
    throw std::invalid_argument(msg.str());
  }
}

void check_scan(const ScanView& scan) {
  if (!std::isfinite(scan.angle_min) || !std::isfinite(scan.angle_increment)) {
    throw std::invalid_argument("lidar_filter: scan angle_min/angle_increment must be finite");
  }
  if (std::isnan(scan.range_min) || std::isnan(scan.range_max) || scan.range_min > scan.range_max) {
    std::ostringstream msg;
    msg << "lidar_filter: scan range_min " << scan.range_min << " > range_max " << scan.range_max;
    throw std::invalid_argument(msg.str());
  }
}

template <typename Keep>
void convert(const ScanView& scan, geometry::PointSet& out, Keep&& keep) {
  check_scan(scan);
  out.clear();
  out.reserve(scan.ranges.size());
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    // NaN fails both comparisons; +-inf fails one of them unless range_max is itself infinite.
    if (!std::isfinite(r) || !(r >= scan.range_min && r <= scan.range_max)) continue;
    const double theta = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const geometry::Point2 p{r * std::cos(theta), r * std::sin(theta), 1.0};
    if (keep(p)) out.push_back(p);
  }
}

}  // namespace

void Config::validate() const {
  check_interval(x, "x");
  check_interval(y, "y");
  check_interval(r, "r");
}

geometry::PointSet scan_to_points(const ScanView& scan) {
  geometry::PointSet out;
  convert(scan, out, [](const geometry::Point2&) { return true; });
  return out;
}

LidarFilter::LidarFilter(const Config& config) : config_(config) {
  config_.validate();
}

bool LidarFilter::keeps(const geometry::Point2& p) const {
  const bool in_box = config_.x.contains(p.x) && config_.y.contains(p.y);
  const bool in_annulus = config_.r.unbounded() || config_.r.contains(std::hypot(p.x, p.y));
  return config_.combination == Combination::kUnion ? (in_box || in_annulus)
                                                    : (in_box && in_annulus);
}

geometry::PointSet LidarFilter::filter(const ScanView& scan) const {
  geometry::PointSet out;
  filter(scan, out);
  return out;
}

void LidarFilter::filter(const ScanView& scan, geometry::PointSet& out) const {
  convert(scan, out, [this](const geometry::Point2& p) { return keeps(p); });
}

geometry::PointSet LidarFilter::filter(std::span<const geometry::Point2> points) const {
  geometry::PointSet out;
  out.reserve(points.size());
  for (const auto& p : points) {
    if (keeps(p)) out.push_back(p);
  }
  return out;
}

}  // namespace engrais::lidar_filter
