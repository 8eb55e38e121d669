#include "engrais/navigation/navigator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_helpers.hpp"

namespace nav = engrais::navigation;
using navtest::line;

namespace {

nav::NavigatorParams params() {
  nav::NavigatorParams p;
  p.fuzzy.fll_path = navtest::kFll;
  return p;
}

// Rows at y = +-0.6 and +-1.8 seen ahead by the front lidar.
engrais::geometry::LineList front_rows_impl() {
  engrais::geometry::LineList l;
  for (double b : {1.8, 0.6, -0.6, -1.8}) l.push_back(line(0.0, b, 0.2, 3.0, 20));
  return l;
}

// Rows at these offsets seen ahead by the front lidar.
engrais::geometry::LineList rows_at(std::initializer_list<double> offsets) {
  engrais::geometry::LineList l;
  for (double b : offsets) l.push_back(line(0.0, b, 0.2, 3.0, 20));
  return l;
}

// The lane ratio after 10 s of lane following past `plants` (lidar frame, from the 13th period)
// with the clearance counting plants down to `reach_inside` under a centred wheel.
double clearance_ratio(const engrais::geometry::LineList& rows,
                       const engrais::geometry::PointSet& plants, double reach_inside) {
  auto p = params();
  p.clearance.reach_inside = reach_inside;
  nav::Navigator n(p);
  nav::NavOutput out;
  double t = 0;
  for (int i = 0; i < 40; ++i) {
    n.add_lines(nav::LidarId::Front, t, rows, i >= 12 ? plants : engrais::geometry::PointSet{});
    out = n.step(t += 0.25);
  }
  EXPECT_EQ(out.nav.state, "Forward");
  return out.nav.ratio.value_or(NAN);
}

// The ratio of a target max_shift off the centre of a lane of half width half_d, to within the
// estimate's few millimetres.
double full_shift_ratio(double half_d) {
  const double shift = params().clearance.max_shift;
  return (half_d - shift + 0.005) / (half_d + shift - 0.005) - 1.0;
}

TEST(Navigator, InitialisesThenDrivesForward) {
  std::vector<std::string> log;
  nav::Navigator n(params(), [&log](std::string_view m) { log.emplace_back(m); });
  nav::NavOutput out;
  double t = 0;
  for (int i = 0; i < 12; ++i) {
    n.add_lines(nav::LidarId::Front, t, front_rows_impl());
    out = n.step(t += 0.25);
  }
  EXPECT_EQ(out.nav.track, nav::TrackStatus::Tracking);
  EXPECT_NEAR(out.nav.row_spacing, 1.2, 1e-9);
  EXPECT_EQ(out.nav.state, "Forward");
  ASSERT_EQ(out.nav.lines.size(), 4u);
  ASSERT_TRUE(out.nav.ratio && out.nav.angle);
  EXPECT_NEAR(*out.nav.ratio, 0.0, 1e-9);
  EXPECT_GT(out.command.left, 0.15);
  EXPECT_FALSE(log.empty());
}

TEST(Navigator, ShiftsTheTargetAwayFromPlantsNearTheWheelPath) {
  // 0.15 m wanted between a wheel's outer edge (0.35 m) and a plant; the 1.2 m lane leaves a
  // centred wheel 0.25 m to its rows, so half of that, 0.125 m, is asked for.
  auto wanting = params();
  wanting.clearance.margin = 0.15;
  nav::Navigator n(wanting);
  nav::NavOutput out;
  double t = 0;
  // A left-row plant 0.14 m into the lane just ahead (lidar frame: robot x - 0.5), 0.11 m from
  // the left wheel's outer edge: the target moves 0.015 m right.
  const engrais::geometry::PointSet plants{{0.6, 0.46}, {0.8, -0.6}, {1.0, 0.6}};
  for (int i = 0; i < 30; ++i) {
    n.add_lines(nav::LidarId::Front, t, front_rows_impl(),
                i >= 12 ? plants : engrais::geometry::PointSet{});
    out = n.step(t += 0.25);
  }
  EXPECT_EQ(out.nav.state, "Forward");
  ASSERT_TRUE(out.nav.ratio);
  // Target about 0.015 m right of the centre: the robot reads as nearer the left row. (The rows
  // stand still while the wheels are told to drive, so the estimate's angle carries a few
  // milliradians of that disagreement: the plant's distance across the rows moves with it.)
  EXPECT_LT(*out.nav.ratio, 0.595 / 0.605 - 1.0);
  EXPECT_GT(*out.nav.ratio, 0.57 / 0.63 - 1.0);
  auto p = wanting;
  p.clearance.enabled = false;
  nav::Navigator plain(p);
  t = 0;
  for (int i = 0; i < 30; ++i) {
    plain.add_lines(nav::LidarId::Front, t, front_rows_impl(),
                    i >= 12 ? plants : engrais::geometry::PointSet{});
    out = plain.step(t += 0.25);
  }
  EXPECT_NEAR(*out.nav.ratio, 0.0, 1e-6);
  // Plants that leave the margin anyway (a row scattered by 0.05 m) move nothing.
  nav::Navigator wide(wanting);
  const engrais::geometry::PointSet comfortable{{0.6, 0.55}, {0.8, -0.55}};
  t = 0;
  for (int i = 0; i < 30; ++i) {
    wide.add_lines(nav::LidarId::Front, t, front_rows_impl(),
                   i >= 12 ? comfortable : engrais::geometry::PointSet{});
    out = wide.step(t += 0.25);
  }
  EXPECT_NEAR(*out.nav.ratio, 0.0, 1e-6);
}

TEST(Navigator, KeepsClearOfAPlantUntilTheWheelIsBesideIt) {
  // The wheels are on the robot's axle: a plant 0.3 m ahead is the one they reach next, and the
  // target must still stand away from it (a window that starts further ahead lets the target
  // return to the centre just as the wheel passes the plant).
  auto wanting = params();
  wanting.clearance.margin = 0.15;
  const auto ratio_with = [&](double near) {
    auto p = wanting;
    p.clearance.near = near;
    nav::Navigator n(p);
    nav::NavOutput out;
    double t = 0;
    // A left-row plant 0.14 m into the lane 0.3 m ahead of the axle (lidar frame: x - 0.5).
    const engrais::geometry::PointSet plants{{-0.2, 0.46}};
    for (int i = 0; i < 30; ++i) {
      n.add_lines(nav::LidarId::Front, t, front_rows_impl(),
                  i >= 12 ? plants : engrais::geometry::PointSet{});
      out = n.step(t += 0.25);
    }
    EXPECT_EQ(out.nav.state, "Forward");
    return out.nav.ratio.value_or(NAN);
  };
  EXPECT_LT(ratio_with(params().clearance.near), 0.595 / 0.605 - 1.0);
  EXPECT_NEAR(ratio_with(0.5), 0.0, 1e-3);
}

TEST(Navigator, InANarrowLaneAPlantBeyondTheRowBandStillCountsNearAWheel) {
  // Rows 1.0 m apart: a centred wheel's outer edge (0.35 m) is 0.15 m from each row, and the
  // band that counts as a row is 0.125 m. A left-row plant 0.16 m into the lane, 0.01 m from
  // that edge, lies beyond the band: it still moves the target right, by max_shift.
  const auto narrow = rows_at({1.5, 0.5, -0.5, -1.5});
  const engrais::geometry::PointSet plants{{0.6, 0.34}, {0.8, -0.5}, {1.0, 0.5}};
  // The whole shift, to within the estimate's few millimetres (see the test above).
  EXPECT_LT(clearance_ratio(narrow, plants, 0.05), full_shift_ratio(0.5));
  // Counted only down to the wheel's edge (0.15 m into the lane): nothing moves.
  EXPECT_NEAR(clearance_ratio(narrow, plants, 0.0), 0.0, 0.02);
}

TEST(Navigator, AWeedUnderAWheelDoesNotPushTheOtherWheelOntoItsRow) {
  // Rows 0.92 m apart. A weed 0.317 m left of the lane centre reaches 3 cm under a centred left
  // wheel's outer edge (0.35 m), deeper than the shift can clear; a crop 0.42 m right leaves a
  // centred right wheel 0.07 m. Counted as the left row's, the weed put the target midway
  // between the two limits, max_shift right, and the right wheel met the crop. It stays centred.
  const auto narrow = rows_at({1.38, 0.46, -0.46, -1.38});
  const engrais::geometry::PointSet weed_and_crop{{0.6, 0.317}, {0.7, -0.42}};
  const double reach = params().clearance.reach_inside;
  EXPECT_NEAR(clearance_ratio(narrow, weed_and_crop, reach), 0.0, 0.02);
  EXPECT_LT(clearance_ratio(narrow, weed_and_crop, 0.05), full_shift_ratio(0.46));
  // A plant the shift can clear still moves the target away from it.
  EXPECT_LT(clearance_ratio(narrow, {{0.6, 0.345}}, reach), full_shift_ratio(0.46));
}

TEST(Navigator, RatioGainScalesAndSaturatesTheLaneRatio) {
  // Rows seen 0.1 m to the right of where a centred robot sees them.
  const auto off = rows_at({1.7, 0.5, -0.7, -1.9});
  const auto ratio_with = [&](double gain) {
    auto p = params();
    p.ratio_gain = gain;
    p.clearance.enabled = false;
    nav::Navigator n(p);
    nav::NavOutput out;
    double t = 0;
    for (int i = 0; i < 12; ++i) {
      n.add_lines(nav::LidarId::Front, t, front_rows_impl());
      out = n.step(t += 0.25);
    }
    for (int i = 0; i < 30; ++i) {
      n.add_lines(nav::LidarId::Front, t, off);
      out = n.step(t += 0.25);
    }
    return out.nav.ratio.value_or(NAN);
  };
  const double one = ratio_with(1.0);
  EXPECT_LT(one, -0.1);                           // nearer the left row
  EXPECT_NEAR(ratio_with(2.0), 2.0 * one, 0.01);  // the filter follows slightly different paths
  EXPECT_DOUBLE_EQ(ratio_with(50.0), -1.0);
}

TEST(Navigator, RejectsNonFiniteInputsWithReason) {
  std::vector<std::string> log;
  nav::Navigator n(params(), [&log](std::string_view m) { log.emplace_back(m); });
  double t = 0;
  for (int i = 0; i < 12; ++i) {
    n.add_lines(nav::LidarId::Front, t, front_rows_impl());
    n.step(t += 0.25);
  }
  auto bad = front_rows_impl();
  bad[1].slope = NAN;
  bad[2].intercept = -INFINITY;
  const auto why = n.add_lines(nav::LidarId::Front, t, bad);
  ASSERT_EQ(why.size(), 2u);
  EXPECT_NE(why[0].find("non-finite"), std::string::npos);
  EXPECT_EQ(n.add_lines(nav::LidarId::Back, NAN, front_rows_impl()).size(), 1u);
  const auto out = n.step(t += 0.25);
  EXPECT_EQ(out.rejected.size(), 3u);
  EXPECT_TRUE(std::isfinite(out.command.left) && std::isfinite(out.command.right));
  for (const auto& l : out.nav.lines) {
    EXPECT_TRUE(std::isfinite(l.line.slope));
    EXPECT_TRUE(std::isfinite(l.line.intercept));
  }
  EXPECT_GE(log.size(), 3u);
}

TEST(Navigator, DropsStaleMessages) {
  nav::Navigator n(params());
  n.step(10.0);
  EXPECT_EQ(n.add_lines(nav::LidarId::Front, 9.0, front_rows_impl()).size(), 1u);
  EXPECT_TRUE(n.add_lines(nav::LidarId::Front, 10.1, front_rows_impl()).empty());
}

}  // namespace
