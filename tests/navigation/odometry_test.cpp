// Wheel odometry: exact arcs from piecewise-constant wheel speeds, late readings, stale links.
#include <gtest/gtest.h>

#include <cmath>

#include "engrais/navigation/odometry.hpp"

namespace nav = engrais::navigation;

namespace {

void feed(nav::WheelOdometry& odo, double t, double left, double right) {
  ASSERT_TRUE(odo.add(nav::Wheel::Left, t, left));
  ASSERT_TRUE(odo.add(nav::Wheel::Right, t, right));
}

}  // namespace

TEST(WheelOdometry, StraightDriveIsSpeedTimesTime) {
  nav::WheelOdometry odo;
  feed(odo, 0.0, 0.2, 0.2);
  EXPECT_FALSE(odo.advance_to(0.0).distance > 0.0);
  const nav::Motion m = odo.advance_to(0.25);
  EXPECT_TRUE(m.valid);
  EXPECT_NEAR(m.dx, 0.05, 1e-12);
  EXPECT_NEAR(m.dy, 0.0, 1e-12);
  EXPECT_NEAR(m.dyaw, 0.0, 1e-12);
  EXPECT_NEAR(m.distance, 0.05, 1e-12);
}

TEST(WheelOdometry, ArcEndsOnTheCircle) {
  // Left 0.1, right 0.3 m/s on a 0.55 m track: radius 0.55 m, yaw rate 0.3636 rad/s.
  nav::WheelOdometry odo;
  for (int i = 0; i <= 40; ++i) feed(odo, 0.05 * i, 0.1, 0.3);
  const nav::Motion m = odo.advance_to(2.0);
  const double w = 0.2 / 0.55, r = 0.2 / w, yaw = w * 2.0;
  EXPECT_NEAR(m.dyaw, yaw, 1e-9);
  EXPECT_NEAR(m.dx, r * std::sin(yaw), 1e-9);
  EXPECT_NEAR(m.dy, r * (1.0 - std::cos(yaw)), 1e-9);
}

TEST(WheelOdometry, SpeedChangeInsideAPeriodIsIntegratedPiecewise) {
  nav::WheelOdometry odo;
  feed(odo, 0.0, 0.2, 0.2);
  feed(odo, 0.1, 0.0, 0.0);
  EXPECT_NEAR(odo.advance_to(0.25).dx, 0.02, 1e-12);
  // A reading stamped before the integration reached it still counts from now on.
  feed(odo, 0.2, 0.4, 0.4);
  EXPECT_NEAR(odo.advance_to(0.5).dx, 0.1, 1e-12);
}

TEST(WheelOdometry, StaleOrMissingWheelMakesTheMotionUnknown) {
  nav::WheelOdometry odo({0.55, 0.5});
  ASSERT_TRUE(odo.add(nav::Wheel::Left, 0.0, 0.2));
  EXPECT_FALSE(odo.advance_to(0.25).valid);  // right wheel never reported
  ASSERT_TRUE(odo.add(nav::Wheel::Right, 0.25, 0.2));
  ASSERT_TRUE(odo.add(nav::Wheel::Left, 0.25, 0.2));
  EXPECT_TRUE(odo.advance_to(0.5).valid);
  EXPECT_FALSE(odo.advance_to(1.5).valid);  // nothing since 0.25 s: the link is dead
  EXPECT_FALSE(odo.add(nav::Wheel::Left, 1.6, std::nan("")));
}

TEST(WheelOdometry, ComposeChainsFrames) {
  const nav::Motion a{1.0, 0.0, M_PI / 2, 1.0, true};
  const nav::Motion b{1.0, 0.0, 0.0, 1.0, true};
  const nav::Motion c = nav::compose(a, b);
  EXPECT_NEAR(c.dx, 1.0, 1e-12);
  EXPECT_NEAR(c.dy, 1.0, 1e-12);
  EXPECT_NEAR(c.distance, 2.0, 1e-12);
  EXPECT_TRUE(c.valid);
}
