// Least-squares fits. An earlier implementation's OLS divided by zero on vertical or degenerate
// samples; here such inputs give no line, never NaN.
#include <gtest/gtest.h>

#include <Eigen/Dense>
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

TEST(LineFit, OrthogonalFitIsUnbiasedOnASteepLineWhereOrdinaryIsNot) {
  // Points of y = 2x + 1 offset by +-15 cm across the line, the error equation (3) of
  // docs/design/findlines.md measures; on this steep line that is mostly an error in x, which
  // attenuates the slope of y regressed on x (to 1.87 here) while the total least squares recovers
  // the line exactly.
  PointSet pts;
  const double nx = -2.0 / std::sqrt(5.0), ny = 1.0 / std::sqrt(5.0);
  for (int i = 0; i < 20; ++i) {
    const double t = 0.1 * i;
    for (const double off : {0.15, -0.15})
      pts.push_back({t + off * nx, 2.0 * t + 1.0 + off * ny, 1.0});
  }
  const auto total = fit_line(pts, {true, false});
  const auto ordinary = fit_line(pts, {false, false});
  ASSERT_TRUE(total && ordinary);
  EXPECT_NEAR(total->slope, 2.0, 1e-9);
  EXPECT_NEAR(total->intercept, 1.0, 1e-9);
  EXPECT_LT(ordinary->slope, 1.9);
  EXPECT_GT(ordinary->intercept, 1.1);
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

// The closed-form principal axis of the accumulator against Eigen's eigen-decomposition of the
// same scatter matrix, on random clouds of every elongation and direction.
TEST(LineFit, OrthogonalFitMatchesEigensolverOnRandomClouds) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> angle(-1.5, 1.5), spread(0.01, 2.0), u(-1.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    const double t = angle(rng), along = spread(rng), across = spread(rng) * (trial % 4 == 0);
    PointSet pts;
    for (int i = 0; i < 3 + trial % 20; ++i) {
      const double s = along * u(rng), n = across * u(rng) + 0.001 * u(rng);
      pts.push_back(
          {5.0 + s * std::cos(t) - n * std::sin(t), -2.0 + s * std::sin(t) + n * std::cos(t), 1.0});
    }
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : pts) mean += Eigen::Vector2d(p.x, p.y);
    mean /= static_cast<double>(pts.size());
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (const auto& p : pts) {
      const Eigen::Vector2d d = Eigen::Vector2d(p.x, p.y) - mean;
      scatter += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(scatter);
    const Eigen::Vector2d axis = solver.eigenvectors().col(1);
    const auto line = fit_line(pts, {true, false});
    if (std::abs(axis.x()) < 1e-3) continue;  // steeper than the fit may return
    ASSERT_TRUE(line) << "trial " << trial;
    EXPECT_NEAR(std::atan(line->slope), std::atan(axis.y() / axis.x()), 1e-9) << "trial " << trial;
    EXPECT_NEAR(line->intercept, mean.y() - line->slope * mean.x(), 1e-6) << "trial " << trial;
  }
}
