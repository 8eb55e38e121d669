// The drive guard between the FSM and the wheels: obstacles in the direction of travel, one lidar
// lost, a flat battery and stops imposed from outside.
#include <gtest/gtest.h>

#include "engrais/navigation/drive_guard.hpp"

namespace en = engrais::navigation;
namespace eo = engrais::obstacle;

namespace {

bool said(const std::vector<std::string>& lines, const std::string& part) {
  for (const auto& l : lines)
    if (l.find(part) != std::string::npos) return true;
  return false;
}

eo::CorridorReport box_at(double distance) {
  eo::CorridorReport r;
  r.blocked = true;
  r.what = "object 0.30 m wide";
  r.distance = distance;
  return r;
}

}  // namespace

TEST(DriveGuard, AnObstacleStopsOnlyTheMotionTowardIt) {
  en::DriveGuardParams p;
  p.obstacle_stop = true;
  p.gate = {1.0, 2};
  en::DriveGuard guard(p);
  guard.corridor(0.0, +1, box_at(1.2));
  guard.corridor(0.025, +1, box_at(1.2));
  const auto forward = guard.apply(0.25, {0.2, 0.2});
  EXPECT_EQ(forward.command.left, 0.0);
  EXPECT_EQ(forward.command.right, 0.0);
  EXPECT_NE(forward.reason.find("obstacle ahead"), std::string::npos) << forward.reason;
  EXPECT_TRUE(said(forward.warnings, "robot stopped"));
  EXPECT_TRUE(guard.apply(0.5, {0.2, 0.2}).warnings.empty()) << "said once";
  const auto backward = guard.apply(0.5, {-0.2, -0.2});
  EXPECT_EQ(backward.command.left, -0.2);
  const auto spin = guard.apply(0.5, {0.05, -0.05});
  EXPECT_EQ(spin.command.left, 0.05);
  guard.corridor(0.6, +1, {});
  EXPECT_EQ(guard.apply(0.9, {0.2, 0.2}).command.left, 0.0) << "clear for 0.9 s only";
  const auto again = guard.apply(1.1, {0.2, 0.2});
  EXPECT_EQ(again.command.left, 0.2);
  EXPECT_TRUE(said(again.notices, "corridor clear"));
}

TEST(DriveGuard, OneLidarLostSlowsTheRobotAndNamesIt) {
  en::DriveGuardParams p;
  p.lidar_timeout = 0.5;
  p.single_lidar_speed = 0.5;
  en::DriveGuard guard(p);
  for (int i = 0; i <= 40; ++i) {
    const double t = 0.025 * i;
    guard.lines(t, en::LidarId::Back);
    if (t < 0.3) guard.lines(t, en::LidarId::Front);
  }
  const auto v = guard.apply(1.0, {0.2, 0.1});
  EXPECT_DOUBLE_EQ(v.command.left, 0.1);
  EXPECT_DOUBLE_EQ(v.command.right, 0.05);
  EXPECT_TRUE(said(v.warnings, "front lidar lost")) << v.reason;
  EXPECT_TRUE(said(v.warnings, "continuing on the back lidar at 50 % speed"));
  EXPECT_TRUE(guard.apply(1.25, {0.2, 0.1}).warnings.empty()) << "said once";
  // Both silent: not this guard's business (the silence guard stops the robot).
  EXPECT_FALSE(guard.lost_lidar(5.0).has_value());
  guard.lines(5.0, en::LidarId::Front);
  guard.lines(5.0, en::LidarId::Back);
  const auto back = guard.apply(5.0, {0.2, 0.1});
  EXPECT_DOUBLE_EQ(back.command.left, 0.2);
  EXPECT_TRUE(said(back.notices, "front lidar back"));
}

TEST(DriveGuard, ALowBatteryStopsTheRobotAndSaysSo) {
  en::DriveGuardParams p;
  p.battery_min_percent = 15.0;
  en::DriveGuard guard(p);
  guard.battery(0.0, "left", std::nan(""));  // not reported: ignored
  guard.battery(0.0, "left", 40.0);
  EXPECT_EQ(guard.apply(0.0, {0.2, 0.2}).command.left, 0.2);
  guard.battery(1.0, "right", 12.5);
  const auto v = guard.apply(1.0, {0.2, 0.2});
  EXPECT_EQ(v.command.left, 0.0);
  EXPECT_NE(v.reason.find("battery low: 12.5 % (right wheel) below 15.0 %"), std::string::npos)
      << v.reason;
  EXPECT_TRUE(said(v.warnings, "battery low"));
  guard.battery(2.0, "right", 16.0);
  EXPECT_EQ(guard.apply(2.0, {0.2, 0.2}).command.left, 0.2);
}

TEST(DriveGuard, AnImposedStopWinsAndIsNamed) {
  en::DriveGuard guard(en::DriveGuardParams{});
  const auto v = guard.apply(0.0, {0.2, 0.2}, "emergency stop");
  EXPECT_EQ(v.command.left, 0.0);
  EXPECT_EQ(v.reason, "emergency stop");
  EXPECT_TRUE(said(v.warnings, "navigation stopped: emergency stop"));
  EXPECT_TRUE(said(guard.apply(0.1, {0.2, 0.2}).notices, "released"));
}

TEST(DriveGuard, BadParametersAreRefused) {
  en::DriveGuardParams p;
  p.single_lidar_speed = 0.0;
  EXPECT_THROW(en::DriveGuard{p}, std::invalid_argument);
  p = {};
  p.battery_min_percent = 120;
  EXPECT_THROW(en::DriveGuard{p}, std::invalid_argument);
}
