#include "engrais/navigation/row_direction_memory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "engrais/navigation/path_clearance.hpp"
#include "lidar_returns.hpp"

namespace nav = engrais::navigation;
using engrais::geometry::PointSet;
using namespace engrais::test;

namespace {

nav::Motion moved(double dx, double dy, double dyaw) {
  nav::Motion m;
  m.dx = dx, m.dy = dy, m.dyaw = dyaw, m.valid = true;
  return m;
}

TEST(RowDirectionMemory, CarriesWhatItSawWithTheRobot) {
  nav::RowDirectionMemory memory;
  memory.update(0.0, {}, {{2.0, 1.0}}, 0.0);
  // Half a metre forward, then a quarter turn to the left: the plant 1.5 m ahead and 1 m left
  // now stands 1 m ahead... of the old heading, i.e. 1.5 m to the right and 1 m ahead.
  memory.update(0.25, moved(0.5, 0.0, std::numbers::pi / 2), {}, 0.0);
  ASSERT_EQ(memory.objects().size(), 1u);
  EXPECT_NEAR(memory.objects()[0].x, 1.0, 1e-12);
  EXPECT_NEAR(memory.objects()[0].y, -1.5, 1e-12);
}

TEST(RowDirectionMemory, ForgetsOldPeriodsAndWhatItCannotCarry) {
  nav::RowDirectionMemory memory({1.0});
  memory.update(0.0, {}, {{2.0, 0.0}}, 0.0);
  memory.update(0.5, moved(0, 0, 0), {{3.0, 0.0}}, 0.0);
  EXPECT_EQ(memory.objects().size(), 2u);
  memory.update(1.25, moved(0, 0, 0), {{4.0, 0.0}}, 0.0);  // the first is 1.25 s old
  EXPECT_EQ(memory.objects().size(), 2u);
  memory.update(1.5, {}, {{5.0, 0.0}}, 0.0);  // no odometry: nothing can be carried
  ASSERT_EQ(memory.objects().size(), 1u);
  EXPECT_EQ(memory.objects()[0].x, 5.0);
  // The same plant seen again is one object, as row_direction() counts them.
  memory.update(1.75, moved(0, 0, 0), {{5.01, 0.0}}, 0.05);
  EXPECT_EQ(memory.objects().size(), 1u);
  EXPECT_THROW(nav::RowDirectionMemory({-1.0}), std::invalid_argument);
}

// Sparse rows (1.37 m apart, a plant every 0.88 m) among as many weeds, before a robot that
// stands still: each period the lidars catch each object's returns only half the time (far,
// thin stems between scan lines, others in front). 20 draws of each of three directions.
TEST(RowDirectionMemory, SteadierThanOnePeriodBeforeSparseRows) {
  int single_right = 0, single_wrong = 0, memory_right = 0, memory_wrong = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    for (double angle : {-0.3, 0.0, 0.2}) {
      std::mt19937 rng(seed);
      PointSet objects;
      sow_rows(angle, 1.37, 0.88, 0.05, rng, [&](double x, double y) {
        objects.push_back({x, y, 1.0});
      });
      std::uniform_real_distribution<double> wx(1.0, 4.5), wy(-2.0, 2.0);
      for (int i = 0; i < 10; ++i) objects.push_back({wx(rng), wy(rng), 1.0});
      nav::RowDirectionMemory memory;
      std::bernoulli_distribution caught(0.5);
      for (int k = 0; k < 8; ++k) {
        PointSet points;
        for (const auto& o : objects)
          if (caught(rng)) seen(o.x, o.y, rng, points);
        memory.update(0.25 * k, moved(0, 0, 0), points, 0.05);
        const auto one = nav::row_direction(points);
        const auto all = nav::row_direction_of_objects(memory.objects());
        if (one) ++(std::abs(*one - angle) < 0.06 ? single_right : single_wrong);
        if (k >= 3 && all) ++(std::abs(*all - angle) < 0.06 ? memory_right : memory_wrong);
      }
    }
  }
  // One period alone is right in 120 of 480 periods and wrong in 116; the memory, over the last
  // five periods of each draw (300), right in 135 and wrong in 51. Scaled to 300 periods:
  const int single_right_300 = single_right * 5 / 8, single_wrong_300 = single_wrong * 5 / 8;
  EXPECT_GE(memory_right, single_right_300 + 40) << single_right << " " << memory_right;
  EXPECT_LE(memory_wrong, single_wrong_300 - 15) << single_wrong << " " << memory_wrong;
}

TEST(RowBands, ARowsPlantHasItsRowAWeedOnlyWhatLinesUpWithIt) {
  // Two rows along x at y = -0.5 and 0.5, plants every 0.5 m; a weed at (1.2, 0.1) and another
  // 0.9 m further on nearly in line with it (what passes the neighbour test).
  PointSet objects;
  for (double x = 1.0; x <= 4.0; x += 0.5)
    objects.push_back({x, -0.5}), objects.push_back({x, 0.5});
  objects.push_back({1.2, 0.1});
  objects.push_back({2.1, 0.05});
  const nav::RowBands bands(objects, 0.0, 0.1);
  EXPECT_EQ(bands.peak(), 7u);
  EXPECT_EQ(bands.support({2.0, 0.52}), 7u);
  EXPECT_EQ(bands.support({1.2, 0.1}), 2u);
  EXPECT_EQ(bands.support({0.0, 0.3}), 0u);
  EXPECT_EQ(bands.plants({2.0, 0.52}), 7u);
  // A stem seen from a few places falls into two or three cells: objects, not plants.
  PointSet seen_twice = objects;
  seen_twice.push_back({1.24, 0.11});
  seen_twice.push_back({2.14, 0.04});
  const nav::RowBands twice(seen_twice, 0.0, 0.1);
  EXPECT_EQ(twice.support({1.2, 0.1}), 4u);
  EXPECT_EQ(twice.plants({1.2, 0.1}), 2u);
  // Turned: the rows' lines no longer gather them.
  EXPECT_LT(nav::RowBands(objects, 0.3, 0.1).peak(), 4u);
}

TEST(PathClearance, AWeedThatLinesUpWithAnotherDoesNotHoldTheRobotBesideTheRows) {
  // The robot stands in a lane, rows at y = +-0.6; a weed 0.45 m ahead in its path with a second
  // weed 0.9 m beyond it along the rows.
  PointSet points;
  for (double x = 0.8; x <= 4.0; x += 0.4) points.push_back({x, -0.6}), points.push_back({x, 0.6});
  points.push_back({0.45, 0.05});
  points.push_back({1.35, 0.0});
  const nav::PathClearance path;
  // The neighbour test alone takes the weed for a row's plant.
  ASSERT_TRUE(nav::nearest_in_path(points, +1, path, 0.0));
  // Each weed seen from two places, as two objects: still two plants, not a row.
  points.push_back({0.49, 0.06});
  points.push_back({1.39, 0.01});
  const nav::RowBands bands(points, 0.0, path.row_band);
  EXPECT_FALSE(nav::nearest_in_path(points, +1, path, 0.0, &bands));
  // A row's plant in the path still holds it: the robot put on a row.
  PointSet on_a_row = points;
  for (double x = 0.3; x <= 4.0; x += 0.4) on_a_row.push_back({x, 0.2});
  const nav::RowBands row_bands(on_a_row, 0.0, path.row_band);
  const auto d = nav::nearest_in_path(on_a_row, +1, path, 0.0, &row_bands);
  ASSERT_TRUE(d);
  EXPECT_NEAR(*d, 0.3, 1e-9);
}

}  // namespace
