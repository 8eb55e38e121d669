// A tiny kinematic field for closed-loop checks of the navigator (not the project simulator):
// straight rows of point plants, a unicycle robot with lagged wheels, two 180-degree lidars
// whose "findlines" is a least-squares fit of the plants each one sees.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "engrais/geometry/types.hpp"
#include "engrais/navigation/types.hpp"

namespace minifield {

namespace geo = engrais::geometry;

struct Field {
  double spacing = 1.2;  // D, m
  int rows = 6;          // rows at y = k D - D / 2, lanes at y = k D
  double x_start = 0.0, x_end = 6.0;
  double plant_step = 0.15, plant_radius = 0.05;
  std::vector<geo::Point2> plants() const {
    std::vector<geo::Point2> p;
    for (int k = 0; k < rows; ++k)
      for (double x = x_start; x <= x_end + 1e-9; x += plant_step)
        p.push_back({x, k * spacing - spacing / 2});
    return p;
  }
};

struct Robot {
  double x = 0.3, y = 0.0, yaw = 0.0;
  double vl = 0.0, vr = 0.0;  // actual rim speeds
};

inline geo::Pose2 compose(const geo::Pose2& a, const geo::Pose2& b) {
  const geo::Point2 p = a.apply({b.x, b.y});
  return {p.x, p.y, a.yaw + b.yaw};
}

// Lines one lidar sees, in its own frame, one per row with >= 4 visible plants.
inline geo::LineList lidar_lines(const Field& f, const std::vector<geo::Point2>& plants,
                                 const Robot& r, const geo::Pose2& mount, std::mt19937_64& rng,
                                 double noise = 0.01, double range = 4.0) {
  const geo::Pose2 w = compose({r.x, r.y, r.yaw}, mount);
  const double c = std::cos(w.yaw), s = std::sin(w.yaw);
  std::normal_distribution<double> n(0.0, noise);
  geo::LineList out;
  const std::size_t per_row = plants.size() / static_cast<std::size_t>(f.rows);
  for (int k = 0; k < f.rows; ++k) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0, xmin = 1e9, xmax = -1e9;
    int m = 0;
    for (std::size_t j = 0; j < per_row; ++j) {
      const auto& p = plants[static_cast<std::size_t>(k) * per_row + j];
      const double dx = p.x - w.x, dy = p.y - w.y;
      const double lx = c * dx + s * dy + n(rng), ly = -s * dx + c * dy + n(rng);
      if (lx <= 0.05 || std::hypot(lx, ly) > range) continue;
      sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly, ++m;
      xmin = std::min(xmin, lx), xmax = std::max(xmax, lx);
    }
    if (m < 4) continue;
    const double den = m * sxx - sx * sx;
    if (std::abs(den) < 1e-9) continue;
    geo::Line l;
    l.slope = (m * sxy - sx * sy) / den;
    l.intercept = (sy - l.slope * sx) / m;
    l.x_min = xmin, l.x_max = xmax, l.support = static_cast<std::size_t>(m);
    out.push_back(l);
  }
  return out;
}

// Advances the robot by dt under a wheel command (first-order wheel lag).
inline void integrate(Robot& r, const engrais::navigation::WheelCommand& cmd, double dt,
                      double tau = 0.1, double track = 0.55) {
  const double k = dt / (tau + dt);
  r.vl += k * (cmd.left - r.vl);
  r.vr += k * (cmd.right - r.vr);
  const double v = 0.5 * (r.vl + r.vr), w = (r.vr - r.vl) / track;
  r.x += v * std::cos(r.yaw) * dt;
  r.y += v * std::sin(r.yaw) * dt;
  r.yaw += w * dt;
}

// Number of plants under the 1.1 m x 0.4 m body.
inline int crushed(const std::vector<geo::Point2>& plants, const Robot& r, double radius,
                   double half_length = 0.55, double half_width = 0.2) {
  const double c = std::cos(r.yaw), s = std::sin(r.yaw);
  int hits = 0;
  for (const auto& p : plants) {
    const double dx = p.x - r.x, dy = p.y - r.y;
    const double u = c * dx + s * dy, v = -s * dx + c * dy;
    if (std::abs(u) <= half_length + radius && std::abs(v) <= half_width + radius) ++hits;
  }
  return hits;
}

}  // namespace minifield
