// PCL's sequential RANSAC line extraction, the baseline of the benchmark.
#pragma once

#include <span>

#include "engrais/findlines/line_extractor.hpp"

namespace engrais::findlines::bench {

struct RansacOptions {
  double distance = 0.05;       // inlier threshold, m
  int max_iterations = 200;     // per line
  std::size_t min_inliers = 8;  // stop when the best line has fewer
  std::size_t max_lines = 8;
};

// Extracts lines one after the other (SACMODEL_LINE + SAC_RANSAC, optimised coefficients),
// removing each one's inliers, until too few inliers remain.
Result pcl_sequential_ransac(std::span<const geometry::Point2> points, const RansacOptions& opt);

}  // namespace engrais::findlines::bench
