#include "engrais/navigation/fusion.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_helpers.hpp"

namespace nav = engrais::navigation;
using navtest::line;

namespace {

TEST(Fusion, RowSeenByBothLidarsBecomesOneLine) {
  nav::LineFusion f;
  // Row at y = +0.6 in the robot frame: the front lidar (x = +0.5, yaw 0) sees it at y = 0.6
  // ahead, the back lidar (x = -0.5, yaw pi) at y = -0.6 ahead of itself.
  auto r1 = f.add(nav::LidarId::Front, {line(0.0, 0.6, 0.2, 3.0, 20)});
  auto r2 = f.add(nav::LidarId::Back, {line(0.0, -0.6, 0.2, 2.0, 10)});
  EXPECT_EQ(r1.accepted + r2.accepted, 2u);
  const auto w = f.take();
  ASSERT_EQ(w.lines.size(), 1u);
  EXPECT_NEAR(w.lines[0].intercept, 0.6, 1e-9);
  EXPECT_NEAR(w.lines[0].slope, 0.0, 1e-9);
  EXPECT_NEAR(w.lines[0].x_min, -2.5, 1e-9);  // union of both extents
  EXPECT_NEAR(w.lines[0].x_max, 3.5, 1e-9);
  EXPECT_EQ(w.lines[0].support, 30u);
  EXPECT_EQ(w.source_mask[0], 3u);
}

TEST(Fusion, WeightsBySupportAndTransformsSlopes) {
  nav::LineFusion f;
  // y = 0.1 x - 0.5 in the back lidar frame: (x, y) -> (-0.5 - x, -y) keeps the slope and
  // gives b = 0.55 in the robot frame; y = 0.1 x + 0.5 in the front frame gives b = 0.45.
  f.add(nav::LidarId::Back, {line(0.1, -0.5, 0.5, 2.0, 30)});
  f.add(nav::LidarId::Front, {line(0.1, 0.5, 0.5, 2.0, 10)});
  const auto w = f.take();
  ASSERT_EQ(w.lines.size(), 1u);
  EXPECT_NEAR(w.lines[0].slope, 0.1, 1e-9);
  EXPECT_NEAR(w.lines[0].intercept, (30 * 0.55 + 10 * 0.45) / 40.0, 1e-9);
}

TEST(Fusion, ShortFarSegmentPullsALongRowLittle) {
  nav::LineFusion f;
  // A long row through the robot (back lidar, x in [-4.5, -0.5] robot frame) and a row end far
  // ahead whose fit is 0.1 m off at the robot centre: the long one dominates.
  f.add(nav::LidarId::Back, {line(0.0, -0.5, 0.0, 4.0, 30)});
  f.add(nav::LidarId::Front, {line(0.0, 0.6, 3.0, 3.5, 30)});
  const auto w = f.take();
  ASSERT_EQ(w.lines.size(), 1u);
  // The inverse-variance weights give 0.5008: the segment, 3.5 m ahead and 0.5 m long, weighs
  // under 1 % of the row. Weighting by support would give 0.55, by length 0.511; ignoring the
  // segment, 0.5 exactly.
  EXPECT_GT(w.lines[0].intercept, 0.5);
  EXPECT_LT(w.lines[0].intercept, 0.505);
  EXPECT_EQ(w.lines[0].support, 60u);
}

TEST(Fusion, LineJoinsOnlyTheClosestModel) {
  nav::LineFusion f;
  f.add(nav::LidarId::Front, {line(0.0, -0.5, 0.5, 2.0, 10), line(0.0, -0.2, 0.5, 2.0, 10)});
  // Within 0.2 m of both (front-frame intercepts -0.5 and -0.2 stay so in the robot frame).
  f.add(nav::LidarId::Front, {line(0.0, -0.32, 0.5, 2.0, 10)});
  const auto w = f.take();
  ASSERT_EQ(w.lines.size(), 2u);
  std::size_t total = 0;
  for (const auto& l : w.lines) total += l.support;
  EXPECT_EQ(total, 30u);  // counted once, not absorbed by both
}

TEST(Fusion, ZeroSlopeAndInterceptNeedNoRatio) {
  nav::LineFusion f;
  f.add(nav::LidarId::Front, {line(0.0, 0.0, 0.5, 2.0), line(0.0, 0.05, 0.5, 2.0)});
  EXPECT_EQ(f.take().lines.size(), 1u);
}

TEST(Fusion, WindowIsClearedIncludingPoints) {
  nav::LineFusion f;
  f.add(nav::LidarId::Front, {line(0.0, 0.6, 0.5, 2.0)}, {{1.0, 0.6, 1.0}});
  auto w = f.take();
  ASSERT_EQ(w.points.size(), 1u);
  EXPECT_NEAR(w.points[0].x, 1.5, 1e-12);
  w = f.take();
  EXPECT_TRUE(w.lines.empty());
  EXPECT_TRUE(w.points.empty());
}

TEST(Fusion, RejectsNonFiniteWithReasonsAndDropsLinesAcrossTheRobot) {
  nav::LineFusion f;
  auto r = f.add(nav::LidarId::Back, {line(NAN, 0.0), line(0.0, INFINITY), line(1e6, 0.0)},
                 {{NAN, 0.0, 1.0}});
  EXPECT_EQ(r.accepted, 0u);
  ASSERT_EQ(r.rejected.size(), 3u);  // two lines and the point
  EXPECT_NE(r.rejected[0].find("back line 0"), std::string::npos);
  EXPECT_NE(r.rejected[2].find("back point 0"), std::string::npos);
  // A line across the robot is a line findlines may rightly return, not corrupt input.
  EXPECT_EQ(r.dropped, 1u);
  EXPECT_TRUE(f.take().lines.empty());
}

}  // namespace
