#include "engrais/navigation/row_direction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace nav = engrais::navigation;
using engrais::geometry::PointSet;

namespace {

// Rows `spacing` apart running at `angle` (robot frame), plants every `step` m from about 2 to
// 4 m ahead with `jitter` of sowing scatter, each plant seen as `returns` lidar returns.
PointSet rows_ahead(double angle, double spacing, double step, double jitter, std::mt19937& rng,
                    int returns = 3) {
  std::uniform_real_distribution<double> scatter(-jitter, jitter);
  std::normal_distribution<double> noise(0.0, 0.01);
  PointSet out;
  const double c = std::cos(angle), s = std::sin(angle);
  std::uniform_real_distribution<double> phase(0.0, step);  // rows are not sown in step
  for (int row = -2; row <= 1; ++row) {
    const double across = (row + 0.5) * spacing;
    for (double along = 2.0 + phase(rng); along <= 4.0; along += step) {
      const double a = along + scatter(rng), b = across + scatter(rng);
      for (int k = 0; k < returns; ++k)
        out.push_back({c * a - s * b + noise(rng), s * a + c * b + noise(rng), 1.0});
    }
  }
  return out;
}

PointSet weeds(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> x(1.0, 4.5), y(-2.0, 2.0);
  PointSet out;
  for (int i = 0; i < n; ++i) out.push_back({x(rng), y(rng), 1.0});
  return out;
}

TEST(RowDirection, FindsSparseScatteredRowsAmongWeeds) {
  // Rows 0.94 m apart, a plant every 0.58 m with 7 cm of scatter (a field where the lines
  // findlines returns from 2.6 m before the rows are as often across them), 30 weeds: about
  // as many weeds as plants in view.
  int found = 0, wrong = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    for (double angle : {-0.3, 0.0, 0.2}) {
      auto points = rows_ahead(angle, 0.94, 0.58, 0.07, rng);
      const auto w = weeds(30, rng);
      points.insert(points.end(), w.begin(), w.end());
      const auto d = nav::row_direction(points);
      if (d && std::abs(*d - angle) < 0.06) ++found;
      if (d && !(std::abs(*d - angle) < 0.06)) ++wrong;
    }
  }
  EXPECT_GE(found, 54);  // of 60
  EXPECT_LE(wrong, 4);
}

TEST(RowDirection, WeedsAloneShowNoRows) {
  int found = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    if (nav::row_direction(weeds(80, rng))) ++found;
  }
  EXPECT_LE(found, 1);
  EXPECT_FALSE(nav::row_direction({}));
  EXPECT_FALSE(nav::row_direction({{2.0, 0.0}, {2.5, 0.0}}));  // too few pairs to tell
}

}  // namespace
