#include "pcl_baseline.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <cmath>

namespace engrais::findlines::bench {

Result pcl_sequential_ransac(std::span<const geometry::Point2> points, const RansacOptions& opt) {
  // Its "not enough inliers to refine" notes would flood the benchmark output.
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
  Result result;
  result.input_points = points.size();
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(points.size());
  for (const auto& p : points) {
    cloud->push_back({static_cast<float>(p.x), static_cast<float>(p.y), 0.0F});
  }
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_LINE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(opt.distance);
  seg.setMaxIterations(opt.max_iterations);
  pcl::ModelCoefficients coefficients;
  pcl::PointIndices inliers;
  while (cloud->size() >= opt.min_inliers && result.lines.size() < opt.max_lines) {
    seg.setInputCloud(cloud);
    seg.segment(inliers, coefficients);
    if (inliers.indices.size() < opt.min_inliers || coefficients.values.size() < 6) break;
    const double px = coefficients.values[0], py = coefficients.values[1];
    const double dx = coefficients.values[3], dy = coefficients.values[4];
    std::vector<char> taken(cloud->size(), 0);
    double x_min = 1e9, x_max = -1e9;
    for (const int i : inliers.indices) {
      taken[static_cast<std::size_t>(i)] = 1;
      x_min = std::min(x_min, static_cast<double>((*cloud)[static_cast<std::size_t>(i)].x));
      x_max = std::max(x_max, static_cast<double>((*cloud)[static_cast<std::size_t>(i)].x));
    }
    if (std::abs(dx) > 1e-6) {
      geometry::Line line;
      line.slope = dy / dx;
      line.intercept = py - line.slope * px;
      line.x_min = x_min;
      line.x_max = x_max;
      line.support = inliers.indices.size();
      result.lines.push_back(line);
    }
    auto rest = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    rest->reserve(cloud->size() - inliers.indices.size());
    for (std::size_t i = 0; i < cloud->size(); ++i) {
      if (!taken[i]) rest->push_back((*cloud)[i]);
    }
    cloud = rest;
  }
  return result;
}

}  // namespace engrais::findlines::bench
