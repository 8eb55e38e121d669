// Synthetic row scenes for the findlines tests: rows at known spacing around the sensor.
#pragma once

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "engrais/lidar_filter/lidar_filter.hpp"
#include "raycast.hpp"

namespace engrais::findlines::testing {

struct SceneSpec {
  double spacing = 1.5;
  double lateral = 0.0;  // sensor y in the field
  double yaw_deg = 0.0;
  int weeds = 0;                        // scattered between the rows, near the sensor
  double gap_from = 0.0, gap_to = 0.0;  // x range removed from row 3 (left of y = 0)
  std::uint64_t seed = 1;
};

struct Scene {
  std::vector<Stem> stems;
  std::vector<double> row_y;
  geometry::Pose2 sensor;
  geometry::PointSet points;  // sensor frame, scan order
};

// Six rows at y = (k - 2.5) * spacing, so the sensor at y = 0 sits mid-lane between rows 2 and 3.
inline Scene make_scene(const SceneSpec& spec) {
  std::mt19937_64 rng(spec.seed);
  Scene scene;
  scene.sensor = {0.0, spec.lateral, spec.yaw_deg * std::numbers::pi / 180.0};
  scene.stems = make_rows(6, spec.spacing, -2.5 * spec.spacing, -5.0, 6.0, 0.3, 0.01, rng);
  for (int k = 0; k < 6; ++k) scene.row_y.push_back((k - 2.5) * spec.spacing);
  if (spec.gap_to > spec.gap_from) {
    std::erase_if(scene.stems, [&](const Stem& s) {
      return s.row == 3 && s.x >= spec.gap_from && s.x <= spec.gap_to;
    });
  }
  std::uniform_real_distribution<double> wx(0.3, 3.5), wy(-0.5, 0.5);
  for (int w = 0; w < spec.weeds; ++w) {
    // Weeds at least 0.15 m from a row line: inside the lanes.
    const int lane = w % 3 - 1;  // lanes around rows 2 and 3
    const double centre = lane * spec.spacing;
    const double half = spec.spacing / 2 - 0.15;
    scene.stems.push_back({wx(rng), centre + wy(rng) * 2 * half, 0.02, -1});
  }
  const auto scan = cast_scan(scene.stems, scene.sensor, ScanSpec{}, rng);
  scene.points = lidar_filter::scan_to_points(
      {scan.ranges, scan.angle_min, scan.angle_increment, scan.range_min, scan.range_max});
  return scene;
}

}  // namespace engrais::findlines::testing
