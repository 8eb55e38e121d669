// Random start poses: within the bounds (before the first plants, both wheels clear of the rows,
// turned at most 0.35 rad), spread over them, reproducible from the run seed, on a paper field
// and along a bent lane of the family.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engrais/experiments/bench_options.hpp"
#include "engrais/experiments/start_pose.hpp"
#include "engrais/sim/field_family.hpp"

namespace ex = engrais::experiments;
namespace es = engrais::sim;

TEST(StartPose, PaperFieldStartsStayInTheirBoundsAndUseThem) {
  const es::Field f = es::load_field("engrais1", ex::bench_fields_dir());
  const double m = ex::max_start_offset(f);
  EXPECT_NEAR(m, 1.5 / 2 - 0.40, 1e-12);
  const ex::StartPose centred = ex::nominal_start(f);
  EXPECT_EQ(centred.pose.x, 0.0);
  EXPECT_EQ(centred.pose.y, 0.0);
  EXPECT_EQ(centred.pose.yaw, 0.0);
  double lo_off = 1, hi_off = -1, lo_yaw = 1, hi_yaw = -1, lo_x = 0, hi_x = -9;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    const ex::StartPose s = ex::draw_start_pose(f, seed);
    ASSERT_GE(s.along, -3.0);
    ASSERT_LE(s.along, 0.0);
    ASSERT_LE(std::abs(s.offset), m);
    ASSERT_LE(std::abs(s.yaw), 0.35);
    // Straight rows from x = 0: the pose is the relative start itself, and both wheels' outer
    // edges (0.35 m from the centre) stay 5 cm off the rows at y = -0.75 and +0.75.
    EXPECT_NEAR(s.pose.x, s.along, 1e-12);
    EXPECT_NEAR(s.pose.y, s.offset, 1e-12);
    EXPECT_NEAR(s.pose.yaw, s.yaw, 1e-12);
    EXPECT_LE(std::abs(s.pose.y) + 0.35, 0.75 - 0.05 + 1e-12);
    lo_off = std::min(lo_off, s.offset);
    hi_off = std::max(hi_off, s.offset);
    lo_yaw = std::min(lo_yaw, s.yaw);
    hi_yaw = std::max(hi_yaw, s.yaw);
    lo_x = std::min(lo_x, s.along);
    hi_x = std::max(hi_x, s.along);
  }
  EXPECT_LT(lo_off, -0.9 * m);
  EXPECT_GT(hi_off, 0.9 * m);
  EXPECT_LT(lo_yaw, -0.3);
  EXPECT_GT(hi_yaw, 0.3);
  EXPECT_LT(lo_x, -2.8);
  EXPECT_GT(hi_x, -0.2);
}

TEST(StartPose, ReproducibleAndDifferentPerSeedAndField) {
  const es::Field a = es::load_field("engrais2", ex::bench_fields_dir());
  const es::Field b = es::load_field("engrais4", ex::bench_fields_dir());
  EXPECT_EQ(ex::draw_start_pose(a, 3).pose.y, ex::draw_start_pose(a, 3).pose.y);
  EXPECT_NE(ex::draw_start_pose(a, 3).pose.y, ex::draw_start_pose(a, 4).pose.y);
  EXPECT_NE(ex::draw_start_pose(a, 3).pose.y, ex::draw_start_pose(b, 3).pose.y);
}

TEST(StartPose, OnABentLaneTheOffsetIsAcrossTheLane) {
  std::mt19937_64 rng(5);
  es::FamilyParams p = es::draw_family_params(rng);
  p.radius = 150.0;
  p.row_start.assign(p.row_start.size(), 0.0);
  const es::Field f = es::build_family_field(p, rng, "bent");
  const auto lane = f.layout.lane(0);
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const ex::StartPose s = ex::draw_start_pose(f, seed);
    // Before the plants the lane goes on along its tangent at the first plants.
    const double heading = lane.centre.heading_at(lane.x_start + 1e-3);
    EXPECT_NEAR(s.pose.yaw - heading, s.yaw, 1e-12);
    const double dx = s.pose.x - lane.x_start, dy = s.pose.y - lane.centre.y_at(lane.x_start);
    EXPECT_NEAR(dx * std::cos(heading) + dy * std::sin(heading), s.along, 1e-9);
    EXPECT_NEAR(-dx * std::sin(heading) + dy * std::cos(heading), s.offset, 1e-9);
    EXPECT_LE(std::abs(s.offset), p.row_spacing / 2 - 0.40 + 1e-9);
  }
}

TEST(StartPose, NeverPutsAWheelOnACrop) {
  // engrais2's plants stand up to 0.10 m inside their row lines, and a start 0.10 m off centre
  // leaves a wheel's edge 0.05 m from the line: clear of the line, not always of its plants.
  const es::Field f = es::load_field("engrais2", ex::bench_fields_dir());
  ex::StartBounds once;
  once.max_draws = 1;
  int on_a_crop_at_first_draw = 0;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    EXPECT_FALSE(ex::wheel_on_a_crop(f, ex::draw_start_pose(f, seed).pose)) << seed;
    if (ex::wheel_on_a_crop(f, ex::draw_start_pose(f, seed, once).pose)) ++on_a_crop_at_first_draw;
  }
  EXPECT_GT(on_a_crop_at_first_draw, 0);  // the redraw is needed
  // A start that touches a stem is one: a wheel's strip over the first plant of a row.
  const auto& first = f.plants.front();
  EXPECT_TRUE(ex::wheel_on_a_crop(f, {first.x, first.y - 0.275, 0.0}));
}
