#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "engrais/sim/robot.hpp"
#include "engrais/sim/scripted_driver.hpp"

namespace es = engrais::sim;

TEST(Robot, DefaultsAreTheOriginalRobot) {
  const es::RobotParams p;
  EXPECT_EQ(p.wheel_radius, 0.22);
  EXPECT_EQ(p.track, 0.55);
  EXPECT_EQ(p.body_length, 1.1);
  EXPECT_EQ(p.body_width, 0.4);
}

TEST(Robot, StraightLine) {
  es::RobotParams p;
  p.time_constant = 0.0;
  p.max_wheel_accel = 0.0;
  es::DiffDriveRobot robot(p);
  robot.set_command({0.5, 0.5});
  for (int i = 0; i < 400; ++i) robot.step(0.005);
  EXPECT_NEAR(robot.pose().x, 1.0, 1e-12);
  EXPECT_NEAR(robot.pose().y, 0.0, 1e-12);
  EXPECT_NEAR(robot.pose().yaw, 0.0, 1e-12);
}

TEST(Robot, SpeedDifferenceDrivesTheKinematicCircle) {
  es::RobotParams p;
  p.time_constant = 0.0;
  p.max_wheel_accel = 0.0;
  es::DiffDriveRobot robot(p);
  const double vl = 0.4, vr = 0.6;
  const double v = 0.5 * (vl + vr), w = (vr - vl) / p.track, radius = v / w;
  robot.set_command({vl, vr});
  double max_err = 0.0;
  const double dt = 1.0 / 200.0;
  for (int i = 1; i <= 4000; ++i) {
    robot.step(dt);
    const double th = w * i * dt;
    // Starting at the origin facing +x and turning left: centre (0, R).
    max_err = std::max(max_err, std::hypot(robot.pose().x - radius * std::sin(th),
                                           robot.pose().y - radius * (1 - std::cos(th))));
    EXPECT_NEAR(std::hypot(robot.pose().x, robot.pose().y - radius), radius, 1e-9);
  }
  EXPECT_LT(max_err, 1e-9);
}

TEST(Robot, FirstOrderResponseAndAccelerationLimit) {
  es::RobotParams p;
  p.time_constant = 0.1;
  p.max_wheel_accel = 0.0;
  es::DiffDriveRobot robot(p);
  robot.set_command({1.0, 1.0});
  for (int i = 0; i < 20; ++i) robot.step(0.005);  // 0.1 s = one time constant
  EXPECT_NEAR(robot.wheel_speeds().left, 1.0 - std::exp(-1.0), 1e-9);

  p.max_wheel_accel = 1.0;
  p.time_constant = 0.0;
  es::DiffDriveRobot limited(p);
  limited.set_command({1.0, -1.0});
  for (int i = 0; i < 100; ++i) limited.step(0.005);  // 0.5 s at 1 m/s^2
  EXPECT_NEAR(limited.wheel_speeds().left, 0.5, 1e-9);
  EXPECT_NEAR(limited.wheel_speeds().right, -0.5, 1e-9);
}

TEST(Robot, NoiseIsSeeded) {
  es::RobotParams p;
  p.slip_sigma = 0.05;
  p.command_noise_sigma = 0.02;
  const auto run = [&](std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    es::DiffDriveRobot robot(p);
    robot.set_command({0.5, 0.5}, &rng);
    for (int i = 0; i < 1000; ++i) robot.step(0.005, &rng);
    return robot.pose();
  };
  const auto a = run(3), b = run(3), c = run(4);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.yaw, b.yaw);
  EXPECT_NE(a.x, c.x);
}

TEST(Robot, ArcHandlesTurnOnTheSpot) {
  const auto end = es::integrate_arc({1, 2, 0}, 0.0, std::numbers::pi, 0.5);
  EXPECT_NEAR(end.x, 1.0, 1e-12);
  EXPECT_NEAR(end.y, 2.0, 1e-12);
  EXPECT_NEAR(end.yaw, std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(es::wrap_angle(3 * std::numbers::pi), std::numbers::pi, 1e-12);
}

TEST(ScriptedDriver, ConstantAndReplay) {
  const auto c = es::ScriptedDriver::constant({0.3, 0.4});
  EXPECT_EQ(c.command_at(0.0).left, 0.3);
  EXPECT_EQ(c.command_at(1e6).right, 0.4);
  std::istringstream in("t,left,right\n0,0.1,0.2\n1.5,0.3,0.4\n\n");
  const auto r = es::ScriptedDriver::from_csv(in, "cmd.csv");
  EXPECT_EQ(r.command_at(-1).left, 0.0);
  EXPECT_EQ(r.command_at(0.0).left, 0.1);
  EXPECT_EQ(r.command_at(1.49).right, 0.2);
  EXPECT_EQ(r.command_at(1.5).right, 0.4);
  EXPECT_EQ(r.command_at(99).left, 0.3);
}

TEST(ScriptedDriver, BadFilesNameTheLine) {
  const auto error_of = [](const std::string& text) -> std::string {
    std::istringstream in(text);
    try {
      es::ScriptedDriver::from_csv(in, "cmd.csv");
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of(""), "cmd.csv:1: empty file (expected header t,left,right)");
  EXPECT_EQ(error_of("t,l,r\n"), "cmd.csv:1: header must be t,left,right");
  EXPECT_EQ(error_of("t,left,right\n0,1,x\n"), "cmd.csv:2: 'x' is not a number");
  EXPECT_EQ(error_of("t,left,right\n0,1\n"), "cmd.csv:2: expected 3 fields");
  EXPECT_EQ(error_of("t,left,right\n0,1,1\n0,1,1\n"), "cmd.csv:3: t must increase strictly");
}
