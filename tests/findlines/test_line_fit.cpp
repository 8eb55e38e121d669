// Least-squares fits. Guards D11: the original's OLS divided by zero on vertical or degenerate
// samples; here such inputs give no line, never NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engrais/findlines/line_fit.hpp"

using engrais::findlines::fit_line;
using engrais::findlines::FitOptions;
using engrais::geometry::Point2;
using engrais::geometry::PointSet;

TEST(LineFit, RecoversAnExactLineWithBothMethods) {
  PointSet pts;
  for (int i = 0; i < 10; ++i) pts.push_back({0.3 * i, 0.2 * 0.3 * i - 0.75, 1.0});
  for (const bool orthogonal : {true, false}) {
    const auto line = fit_line(pts, {orthogonal, false});
    ASSERT_TRUE(line);
    EXPECT_NEAR(line->slope, 0.2, 1e-9);
    EXPECT_NEAR(line->intercept, -0.75, 1e-9);
  }
}

TEST(LineFit, DegenerateInputsGiveNoLine) {
  EXPECT_FALSE(fit_line(PointSet{}));
  EXPECT_FALSE(fit_line(PointSet{{1.0, 2.0, 1.0}}));
  EXPECT_FALSE(fit_line(PointSet{{1.0, 2.0, 1.0}, {1.0, 2.0, 1.0}, {1.0, 2.0, 1.0}}));
  const PointSet vertical{{1.0, 0.0, 1.0}, {1.0, 1.0, 1.0}, {1.0, 2.0, 1.0}};
  EXPECT_FALSE(fit_line(vertical, {true, false}));
  EXPECT_FALSE(fit_line(vertical, {false, false}));
  const PointSet nan_point{{std::nan(""), 0.0, 1.0}, {1.0, 1.0, 1.0}};
  EXPECT_FALSE(fit_line(nan_point));
}

TEST(LineFit, NeverNaNOnRandomSmallSets) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> coord(-2, 2);  // many repeated coordinates
  for (int trial = 0; trial < 2000; ++trial) {
    PointSet pts(static_cast<std::size_t>(trial % 5));
    for (auto& p : pts) p = {0.5 * coord(rng), 0.5 * coord(rng), 1.0};
    for (const bool orthogonal : {true, false}) {
      if (const auto line = fit_line(pts, {orthogonal, false})) {
        EXPECT_TRUE(std::isfinite(line->slope) && std::isfinite(line->intercept));
      }
    }
  }
}

TEST(LineFit, OrthogonalFitIsUnbiasedOnASteepLine) {
  // Points of y = 2x + 1 offset by +-5 cm along its normal: TLS recovers the line; OLS of y on x
  // would also, but only because the pattern is symmetric.
  PointSet pts;
  const double nx = -2.0 / std::sqrt(5.0), ny = 1.0 / std::sqrt(5.0);
  for (int i = 0; i < 20; ++i) {
    const double t = 0.1 * i;
    for (const double off : {0.05, -0.05})
      pts.push_back({t + off * nx, 2.0 * t + 1.0 + off * ny, 1.0});
  }
  const auto line = fit_line(pts, {true, false});
  ASSERT_TRUE(line);
  EXPECT_NEAR(line->slope, 2.0, 1e-3);
  EXPECT_NEAR(line->intercept, 1.0, 1e-3);
}

TEST(LineFit, WeightsPullTheFit) {
  // Two parallel pairs at y = 0 and y = 1; the weighted fit sits near the heavy pair.
  const PointSet pts{{0.0, 0.0, 9.0}, {1.0, 0.0, 9.0}, {0.0, 1.0, 1.0}, {1.0, 1.0, 1.0}};
  const auto plain = fit_line(pts, {false, false});
  const auto weighted = fit_line(pts, {false, true});
  ASSERT_TRUE(plain && weighted);
  EXPECT_NEAR(plain->intercept, 0.5, 1e-12);
  EXPECT_NEAR(weighted->intercept, 0.1, 1e-12);
}

TEST(LineFit, FarFromTheOriginKeepsPrecision) {
  PointSet pts;
  for (int i = 0; i < 10; ++i) pts.push_back({1e6 + 0.1 * i, 5e5 + 0.05 * i, 1.0});
  const auto line = fit_line(pts);
  ASSERT_TRUE(line);
  EXPECT_NEAR(line->slope, 0.5, 1e-6);
}
