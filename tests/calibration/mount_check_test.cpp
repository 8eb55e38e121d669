#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "engrais/navigation/fusion_consistency.hpp"

namespace nav = engrais::navigation;
namespace geo = engrais::geometry;

namespace {

// The rows y = Y of the robot frame (straight, along the heading) as a lidar truly mounted at
// `mount` sees them, in its own frame.
// `tilt`: each row's line turned toward the lidar at short range (the stems' near faces), by the
// same angle in every lidar's own frame, opposite for rows left and right of it.
geo::LineList seen_from(const geo::Pose2& mount, std::mt19937_64* rng = nullptr,
                        double tilt = 0.0) {
  std::normal_distribution<double> noise(0.0, 0.005);
  geo::LineList lines;
  for (const double row : {-1.5, -0.5, 0.5, 1.5}) {
    const double qx = (row - mount.y) * std::sin(mount.yaw);
    const double qy = (row - mount.y) * std::cos(mount.yaw);
    geo::Line l;
    l.slope = std::tan(-mount.yaw) + (qy > 0 ? tilt : -tilt) + (rng ? noise(*rng) : 0.0);
    l.intercept = qy - l.slope * qx + (rng ? noise(*rng) : 0.0);
    l.x_min = 0.3;
    l.x_max = 3.5;
    l.support = 20;
    lines.push_back(l);
  }
  return lines;
}

nav::Motion straight(double distance) {
  nav::Motion m;
  m.dx = distance;
  m.distance = distance;
  m.valid = true;
  return m;
}

// Feeds `seconds` of 40 Hz line sets of both lidars (true mounts) into the check, periods of
// 0.25 s driving straight; returns the last state.
nav::MountCheck drive(nav::MountConsistency& check, const geo::Pose2& front, const geo::Pose2& back,
                      double seconds, double t0 = 0.0, const nav::Motion& motion = straight(0.05)) {
  std::mt19937_64 rng(7);
  nav::MountCheck last;
  for (int period = 0; period < static_cast<int>(seconds / 0.25); ++period) {
    for (int k = 0; k < 10; ++k) {
      const double t = t0 + period * 0.25 + k * 0.025;
      check.add(nav::LidarId::Front, t, seen_from(front, &rng));
      check.add(nav::LidarId::Back, t, seen_from(back, &rng));
    }
    last = check.close_window(t0 + (period + 1) * 0.25, motion);
  }
  return last;
}

constexpr double kPi = std::numbers::pi;
const geo::Pose2 kFront{0.5, 0.0, 0.0};
const geo::Pose2 kBack{-0.5, 0.0, kPi};

TEST(MountCheck, TrueMountsAgree) {
  nav::MountConsistency check;
  const auto c = drive(check, kFront, kBack, 40.0);
  EXPECT_TRUE(c.valid);
  EXPECT_FALSE(c.exceeded);
  EXPECT_NEAR(c.angle, 0.0, 0.002);
  EXPECT_NEAR(c.offset, 0.0, 0.002);
  EXPECT_EQ(c.pairs, 40u);  // ten set pairs of four rows
}

TEST(MountCheck, TheStemsNearFacesDoNotRaiseIt) {
  // 13 mrad of near-face tilt: front minus back is +26 mrad on one side and -26 on the other,
  // beyond the threshold either way; only the two sides together say the mounts agree. Rows are
  // missing on one side now and then (holes), which must not bias it either.
  nav::MountConsistency check;
  nav::MountCheck c;
  for (int period = 0; period < 160; ++period) {
    for (int k = 0; k < 10; ++k) {
      const double t = period * 0.25 + k * 0.025;
      auto front = seen_from(kFront, nullptr, 0.013);
      if (period % 3 == 0) front.erase(front.begin());  // the right outer row unseen
      check.add(nav::LidarId::Front, t, front);
      check.add(nav::LidarId::Back, t, seen_from(kBack, nullptr, 0.013));
    }
    c = check.close_window((period + 1) * 0.25, straight(0.05));
  }
  EXPECT_TRUE(c.valid);
  EXPECT_FALSE(c.exceeded);
  EXPECT_NEAR(c.angle, 0.0, 0.002);
}

TEST(MountCheck, ATurnedAndShiftedFrontLidarIsReported) {
  // The case: the front lidar 2 cm to the left and turned by 2 deg; the fusion believes
  // the graph. Its lines turn by -2 deg; at the robot centre the shift (-2 cm) and the turn
  // about the lidar (+0.5 m x sin 2 deg) nearly cancel, so the angle is what tells.
  nav::MountConsistency check;
  const double d = 0.035;
  const auto c = drive(check, {0.5, 0.02, d}, kBack, 40.0);
  EXPECT_TRUE(c.valid);
  EXPECT_TRUE(c.exceeded);
  EXPECT_NEAR(c.angle, -d, 0.002);
  EXPECT_NEAR(c.offset, -0.02 + 0.5 * std::sin(d), 0.002);
}

TEST(MountCheck, AShiftedBackLidarIsReportedByItsOffset) {
  nav::MountConsistency check;
  const auto c = drive(check, kFront, {-0.5, 0.05, kPi}, 40.0);
  EXPECT_TRUE(c.exceeded);
  EXPECT_NEAR(c.angle, 0.0, 0.002);
  EXPECT_NEAR(c.offset, 0.05, 0.002);
}

TEST(MountCheck, NothingIsReportedBeforeOneTimeConstant) {
  nav::MountCheckParams p;
  p.time_constant = 10.0;
  nav::MountConsistency check({}, p);
  const auto early = drive(check, kFront, {-0.5, 0.05, kPi}, 5.0);
  EXPECT_FALSE(early.valid);
  EXPECT_FALSE(early.exceeded);
  EXPECT_NEAR(early.offset, 0.05, 0.003);  // measured, not yet trusted
  const auto later = drive(check, kFront, {-0.5, 0.05, kPi}, 6.0, 5.0);
  EXPECT_TRUE(later.valid);
  EXPECT_TRUE(later.exceeded);
}

TEST(MountCheck, TurningPeriodsAreLeftOut) {
  nav::MountConsistency check;
  nav::Motion spin;
  spin.dyaw = 0.2;  // 0.8 rad/s over a 0.25 s period
  spin.valid = true;
  const auto c = drive(check, kFront, {-0.5, 0.05, kPi}, 40.0, 0.0, spin);
  EXPECT_EQ(c.pairs, 0u);
  EXPECT_EQ(c.observed, 0.0);
  EXPECT_FALSE(c.valid);
}

TEST(MountCheck, TheFilterFollowsAMountThatMoves) {
  // A bump moves the back lidar by 5 cm: after three time constants the filter says so.
  nav::MountConsistency check;
  drive(check, kFront, kBack, 40.0);
  const auto c = drive(check, kFront, {-0.5, 0.05, kPi}, 90.0, 40.0);
  EXPECT_TRUE(c.exceeded);
  EXPECT_NEAR(c.offset, 0.05, 0.05 * std::exp(-3.0) + 0.002);
}

}  // namespace
