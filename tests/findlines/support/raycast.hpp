// Test and benchmark helper: a field of vertical stems (circles in the lidar plane) and a planar
// lidar ray-caster with Gaussian range noise, producing LaserScan-shaped ranges.
#pragma once

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "engrais/geometry/types.hpp"

namespace engrais::findlines::testing {

struct Stem {
  double x = 0.0;
  double y = 0.0;
  double radius = 0.02;
  int row = -1;  // index of its crop row; -1 for a weed
};

struct ScanSpec {
  int beams = 360;
  double angle_min = -std::numbers::pi / 2;
  double angle_max = std::numbers::pi / 2;
  double range_min = 0.1;
  double range_max = 4.0;
  double noise = 0.01;

  double increment() const { return (angle_max - angle_min) / (beams - 1); }
};

struct RenderedScan {
  std::vector<float> ranges;  // +inf: no return
  double angle_min = 0.0;
  double angle_increment = 0.0;
  double range_min = 0.0;
  double range_max = 0.0;
};

// Rows along +x at y = first_y + k * spacing, a stem every `step` from x0 to x1, each displaced
// by a uniform jitter in [-jitter, jitter] along both axes.
inline std::vector<Stem> make_rows(int rows, double spacing, double first_y, double x0, double x1,
                                   double step, double jitter, std::mt19937_64& rng,
                                   double radius = 0.02) {
  std::uniform_real_distribution<double> j(-jitter, jitter);
  std::vector<Stem> stems;
  for (int k = 0; k < rows; ++k) {
    for (double x = x0; x <= x1 + 1e-9; x += step) {
      stems.push_back({x + j(rng), first_y + k * spacing + j(rng), radius, k});
    }
  }
  return stems;
}

// Sensor pose in the field frame.
inline RenderedScan cast_scan(const std::vector<Stem>& stems, const geometry::Pose2& sensor,
                              const ScanSpec& spec, std::mt19937_64& rng) {
  RenderedScan scan;
  scan.angle_min = spec.angle_min;
  scan.angle_increment = spec.increment();
  scan.range_min = spec.range_min;
  scan.range_max = spec.range_max;
  scan.ranges.assign(static_cast<std::size_t>(spec.beams), std::numeric_limits<float>::infinity());
  std::vector<const Stem*> near;
  for (const auto& s : stems) {
    if (std::hypot(s.x - sensor.x, s.y - sensor.y) <= spec.range_max + s.radius) near.push_back(&s);
  }
  std::normal_distribution<double> noise(0.0, spec.noise);
  for (int i = 0; i < spec.beams; ++i) {
    const double theta = sensor.yaw + spec.angle_min + i * scan.angle_increment;
    const double dx = std::cos(theta), dy = std::sin(theta);
    double best = std::numeric_limits<double>::infinity();
    for (const Stem* s : near) {
      const double fx = sensor.x - s->x, fy = sensor.y - s->y;
      const double b = fx * dx + fy * dy;
      const double c = fx * fx + fy * fy - s->radius * s->radius;
      const double disc = b * b - c;
      if (disc < 0.0) continue;
      const double t = -b - std::sqrt(disc);
      if (t > 0.0 && t < best) best = t;
    }
    if (best < spec.range_min || best > spec.range_max) continue;
    const double r = spec.noise > 0.0 ? best + noise(rng) : best;
    scan.ranges[static_cast<std::size_t>(i)] = static_cast<float>(r);
  }
  return scan;
}

// The row y = row_y of the field frame, as y = slope x + intercept in the sensor frame.
struct TrueLine {
  double slope = 0.0;
  double intercept = 0.0;
};

inline TrueLine row_in_sensor(double row_y, const geometry::Pose2& sensor) {
  return {std::tan(-sensor.yaw), (row_y - sensor.y) / std::cos(sensor.yaw)};
}

// The general case: the field-frame line y = a x + b seen from `sensor`.
inline TrueLine line_in_sensor(double a, double b, const geometry::Pose2& sensor) {
  const double c = std::cos(sensor.yaw), s = std::sin(sensor.yaw);
  // Two points of the line mapped into the sensor frame.
  const auto to_sensor = [&](double x, double y) {
    const double px = x - sensor.x, py = y - sensor.y;
    return std::pair{c * px + s * py, -s * px + c * py};
  };
  const auto [x0, y0] = to_sensor(sensor.x, a * sensor.x + b);
  const auto [x1, y1] = to_sensor(sensor.x + 1.0, a * (sensor.x + 1.0) + b);
  const double slope = (y1 - y0) / (x1 - x0);
  return {slope, y0 - slope * x0};
}

}  // namespace engrais::findlines::testing
