// Centre-of-mass clustering: consecutive points closer than 10 cm merge, weights and all. An
// earlier implementation merged against the running centroid with 5 cm and dropped the weights.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engrais/findlines/clustering.hpp"
#include "engrais/findlines/params.hpp"

using engrais::findlines::cluster_center_of_mass;
using engrais::geometry::Point2;
using engrais::geometry::PointSet;

TEST(Clustering, DefaultEpsilonIsTheSeeds10cm) {
  EXPECT_DOUBLE_EQ(engrais::findlines::Params{}.cluster_epsilon, 0.10);
}

TEST(Clustering, MergesConsecutiveCloseReturnsIntoWeightedCentroid) {
  const PointSet pts{{1.0, 0.0, 1.0}, {1.03, 0.0, 1.0}, {1.06, 0.0, 2.0}, {2.0, 0.0, 1.0}};
  const auto c = cluster_center_of_mass(pts, 0.10);
  ASSERT_EQ(c.size(), 2U);
  EXPECT_DOUBLE_EQ(c[0].weight, 4.0);
  EXPECT_NEAR(c[0].x, (1.0 + 1.03 + 2 * 1.06) / 4.0, 1e-12);
  EXPECT_DOUBLE_EQ(c[1].weight, 1.0);
  EXPECT_DOUBLE_EQ(c[1].x, 2.0);
}

TEST(Clustering, ComparesWithThePreviousPointNotTheCentroid) {
  // A chain of 8 cm steps: every step is below 10 cm, so it is one cluster although its ends are
  // 40 cm apart (a test against the centroid would split it).
  PointSet pts;
  for (int i = 0; i < 6; ++i) pts.push_back({0.08 * i, 1.0, 1.0});
  const auto c = cluster_center_of_mass(pts, 0.10);
  ASSERT_EQ(c.size(), 1U);
  EXPECT_DOUBLE_EQ(c[0].weight, 6.0);
  EXPECT_NEAR(c[0].x, 0.2, 1e-12);
}

TEST(Clustering, StrictThresholdAndEmptyInput) {
  EXPECT_TRUE(cluster_center_of_mass(PointSet{}, 0.1).empty());
  const PointSet pts{{0.0, 0.0, 1.0}, {0.1, 0.0, 1.0}};  // exactly epsilon apart: not closer
  EXPECT_EQ(cluster_center_of_mass(pts, 0.1).size(), 2U);
  EXPECT_EQ(cluster_center_of_mass(pts, 0.0).size(), 2U);
}

TEST(Clustering, SeparatesStemsOfTwoRows) {
  PointSet pts;
  for (int s = 0; s < 5; ++s) {
    for (int k = 0; k < 3; ++k) pts.push_back({0.3 * s + 0.01 * k, 0.75, 1.0});
  }
  const auto c = cluster_center_of_mass(pts, 0.1);
  ASSERT_EQ(c.size(), 5U);
  for (const auto& p : c) EXPECT_DOUBLE_EQ(p.weight, 3.0);
}
