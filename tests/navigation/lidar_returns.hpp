// Synthetic lidar returns of plants and weeds before the robot, for the row-direction tests:
// as many returns per object as a lidar's beam steps span it, so fewer for farther objects.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>

#include "engrais/geometry/types.hpp"

namespace engrais::test {

using geometry::PointSet;

// The returns a lidar at (0.5, 0) gets from an object 4 cm wide at (x, y): one per 0.33 degree
// step of its beam that the object spans, so about seven at a metre and two at four metres.
inline void seen(double x, double y, std::mt19937& rng, PointSet& out) {
  constexpr double kWidth = 0.04, kBeamStep = 0.0058;
  std::normal_distribution<double> surface(0.0, 0.01);
  const double range = std::hypot(x - 0.5, y);
  const int returns = std::max(1, static_cast<int>(std::lround(kWidth / (range * kBeamStep))));
  for (int k = 0; k < returns; ++k) out.push_back({x + surface(rng), y + surface(rng), 1.0});
}

// Plants of rows `spacing` apart running at `angle` (robot frame), every `step` m from about 2
// to 4 m ahead with `jitter` of sowing scatter: emit(x, y) for each.
template <class Emit>
void sow_rows(double angle, double spacing, double step, double jitter, std::mt19937& rng,
              Emit emit) {
  std::uniform_real_distribution<double> scatter(-jitter, jitter);
  const double c = std::cos(angle), s = std::sin(angle);
  std::uniform_real_distribution<double> phase(0.0, step);  // rows are not sown in step
  for (int row = -2; row <= 1; ++row) {
    const double across = (row + 0.5) * spacing;
    for (double along = 2.0 + phase(rng); along <= 4.0; along += step) {
      const double a = along + scatter(rng), b = across + scatter(rng);
      emit(c * a - s * b, s * a + c * b);
    }
  }
}

// The returns of those rows.
inline PointSet rows_ahead(double angle, double spacing, double step, double jitter,
                           std::mt19937& rng) {
  PointSet out;
  sow_rows(angle, spacing, step, jitter, rng, [&](double x, double y) { seen(x, y, rng, out); });
  return out;
}

// Weeds as large as the plants (the lidar cannot tell them apart), strewn ahead of the robot.
inline PointSet weeds(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> x(1.0, 4.5), y(-2.0, 2.0);
  PointSet out;
  for (int i = 0; i < n; ++i) seen(x(rng), y(rng), rng, out);
  return out;
}

}  // namespace engrais::test
