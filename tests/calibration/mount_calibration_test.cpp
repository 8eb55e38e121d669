#include "engrais/calibration/mount_calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace cal = engrais::calibration;
namespace geo = engrais::geometry;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

struct MountError {
  double yaw = 0.0;
  double lateral = 0.0;
};

// A drive over straight rows along +x (world y = -D/2 + k D), the robot weaving about its lane:
// piecewise-constant wheel speeds reported at 4 Hz (what the motor bridges publish), lines of
// every row within view of each lidar at 40 Hz, computed from the true mounts with white noise.
struct Drive {
  double seconds = 100.0;
  double speed = 0.2;           // m/s
  double weave = 0.04;          // rad, heading amplitude
  double weave_period = 25.0;   // s
  double turn_rate = 0.0;       // rad/s, added to the weave (circles)
  double odometry_scale = 1.0;  // reported rim speed / true ground speed
  double row_spacing = 1.0;
  int rows = 6;
  int only_row = -1;  // >= 0: the field has this row alone
  double noise_slope = 0.01, noise_intercept = 0.01;
  std::uint64_t seed = 3;
  MountError front, back;
};

cal::MountCalibrator drive(const Drive& d, cal::CalibrationParams params = {}) {
  cal::MountCalibrator calibrator(params);
  std::mt19937_64 rng(d.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const geo::Pose2 mounts[2] = {{params.front_nominal.x, params.front_nominal.y + d.front.lateral,
                                 params.front_nominal.yaw + d.front.yaw},
                                {params.back_nominal.x, params.back_nominal.y + d.back.lateral,
                                 params.back_nominal.yaw + d.back.yaw}};
  const double track = params.odometry.wheel_separation;
  double x = 0.0, y = 0.05, yaw = 0.0;
  const double dt = 1.0 / 400.0;
  const int steps = static_cast<int>(d.seconds / dt);
  double v_left = 0.0, v_right = 0.0;
  for (int i = 0; i <= steps; ++i) {
    const double t = i * dt;
    if (i % 100 == 0) {  // 4 Hz: a new wheel speed, held until the next
      const double wanted = d.weave * std::sin(2.0 * kPi * t / d.weave_period);
      const double w = d.turn_rate != 0.0 ? d.turn_rate : 0.5 * (wanted - yaw) - 0.3 * (y - 0.05);
      v_left = d.speed - 0.5 * track * w;
      v_right = d.speed + 0.5 * track * w;
      calibrator.add_wheel(cal::Wheel::Left, t, v_left * d.odometry_scale);
      calibrator.add_wheel(cal::Wheel::Right, t, v_right * d.odometry_scale);
    }
    if (i % 10 == 0) {  // 40 Hz: both lidars
      for (int lidar = 0; lidar < 2; ++lidar) {
        const geo::Pose2& m = mounts[lidar];
        const double ly = y + std::sin(yaw) * m.x + std::cos(yaw) * m.y;
        const double lyaw = yaw + m.yaw;
        geo::LineList lines;
        for (int k = 0; k < d.rows; ++k) {
          if (d.only_row >= 0 && k != d.only_row) continue;
          const double row_y = -0.5 * d.row_spacing + (k - 2) * d.row_spacing;
          const double off = row_y - ly;
          if (std::abs(off) > 2.5) continue;
          // The row y = row_y in the lidar frame: direction -lyaw, through the point of the
          // row level with the lidar.
          const double px = off * std::sin(lyaw), py = off * std::cos(lyaw);
          const double slope = std::tan(-lyaw);
          if (std::abs(slope) > 5.0) continue;
          geo::Line l;
          l.slope = slope + d.noise_slope * gauss(rng);
          l.intercept = py - slope * px + d.noise_intercept * gauss(rng);
          l.x_min = 0.3;
          l.x_max = 4.0;
          l.support = 20;
          lines.push_back(l);
        }
        calibrator.add_lines(lidar == 0 ? cal::LidarId::Front : cal::LidarId::Back, t, lines);
      }
    }
    const double v = 0.5 * (v_left + v_right), w = (v_right - v_left) / track;
    x += v * std::cos(yaw) * dt;
    y += v * std::sin(yaw) * dt;
    yaw += w * dt;
  }
  return calibrator;
}

void expect_recovers(const Drive& d, const cal::CalibrationResult& r, double yaw_tol,
                     double lateral_tol) {
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_NEAR(r.front.yaw, d.front.yaw, yaw_tol);
  EXPECT_NEAR(r.back.yaw, d.back.yaw, yaw_tol);
  EXPECT_NEAR(r.offset_difference, d.front.lateral - d.back.lateral, lateral_tol);
  EXPECT_NEAR(r.front_mount.yaw, d.front.yaw, yaw_tol);
  EXPECT_NEAR(r.back_mount.yaw, kPi + d.back.yaw, yaw_tol);
}

TEST(MountCalibration, RecoversBothYawsAndTheOffsetDifference) {
  for (const auto& [front, back] :
       {std::pair{MountError{3 * kDeg, 0.03}, MountError{-2 * kDeg, -0.01}},
        std::pair{MountError{-2.5 * kDeg, -0.02}, MountError{-2.5 * kDeg, 0.03}},
        std::pair{MountError{0.5 * kDeg, 0.0}, MountError{3 * kDeg, 0.02}},
        std::pair{MountError{0.0, 0.0}, MountError{0.0, 0.0}}}) {
    Drive d;
    d.front = front;
    d.back = back;
    const auto r = drive(d).solve();
    SCOPED_TRACE(testing::Message() << "front " << front.yaw << " rad " << front.lateral
                                    << " m, back " << back.yaw << " rad " << back.lateral << " m");
    expect_recovers(d, r, 0.1 * kDeg, 0.002);
    // The mean anchor keeps the graph's mean lateral position: each offset is off by the true
    // mean, and their difference is right.
    const double mean = 0.5 * (front.lateral + back.lateral);
    EXPECT_NEAR(r.front.lateral, front.lateral - mean, 0.002);
    EXPECT_NEAR(r.back.lateral, back.lateral - mean, 0.002);
    EXPECT_GE(r.rows, 2u);
    EXPECT_GT(r.front.yaw_sigma, 0.0);
  }
}

TEST(MountCalibration, AnAnchoredLidarGivesBothOffsets) {
  Drive d;
  d.front = {1 * kDeg, 0.025};
  d.back = {-1.5 * kDeg, -0.015};
  cal::CalibrationParams p;
  p.anchor = cal::LateralAnchor::Front;
  p.anchor_offset = 0.025;  // measured with a tape
  const auto r = drive(d, p).solve();
  expect_recovers(d, r, 0.1 * kDeg, 0.002);
  EXPECT_NEAR(r.front.lateral, 0.025, 1e-12);
  EXPECT_NEAR(r.back.lateral, -0.015, 0.002);
  EXPECT_NEAR(r.back_mount.y, -0.015, 0.002);
}

TEST(MountCalibration, AYawErrorIsNotTakenForTheRobotsHeading) {
  // Both lidars turned alike: the two lines agree with each other, only the rows' drift across
  // the view while driving tells the yaw. A calibrator that compared the lidars only would say 0.
  Drive d;
  d.front = {2 * kDeg, 0.0};
  d.back = {2 * kDeg, 0.0};
  d.weave = 0.0;
  const auto r = drive(d).solve();
  expect_recovers(d, r, 0.1 * kDeg, 0.002);
}

TEST(MountCalibration, ADistanceScaleErrorCostsLittle) {
  // The wheels report 5 % more than the ground speed (slip): the yaw's error is that fraction of
  // the net lateral drift per metre, small when the robot stays in its lane.
  Drive d;
  d.front = {-3 * kDeg, 0.01};
  d.back = {1 * kDeg, -0.03};
  d.odometry_scale = 1.05;
  const auto r = drive(d).solve();
  expect_recovers(d, r, 0.15 * kDeg, 0.003);
}

TEST(MountCalibration, RefusesAShortDrive) {
  Drive d;
  d.seconds = 30.0;  // 6 m
  d.front = {1 * kDeg, 0.01};
  const auto r = drive(d).solve();
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason.rfind("too short", 0), 0u) << r.reason;
}

TEST(MountCalibration, RefusesADriveThatTurnsTheWholeTime) {
  Drive d;
  d.turn_rate = 0.12;  // a circle of 1.7 m radius
  d.weave = 0.0;
  d.seconds = 120.0;
  const auto r = drive(d).solve();
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason.rfind("turning the whole time", 0), 0u) << r.reason;
}

TEST(MountCalibration, RefusesTooFewRows) {
  Drive d;
  d.only_row = 2;  // the lane's left row only
  const auto r = drive(d).solve();
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason.rfind("too few rows", 0), 0u) << r.reason;
}

TEST(MountCalibration, RefusesWithoutOdometry) {
  cal::MountCalibrator c;
  c.add_lines(cal::LidarId::Front, 0.0, {});
  const auto r = c.solve();
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("wheel status"), std::string::npos) << r.reason;
  EXPECT_FALSE(cal::MountCalibrator().solve().ok);
}

TEST(MountCalibration, RefusesNoisyLinesOverAShortDrive) {
  // Long enough to pass the distance check, but lines this noisy leave the yaws uncertain.
  Drive d;
  d.seconds = 45.0;
  d.noise_slope = 0.15;
  d.noise_intercept = 0.05;
  cal::CalibrationParams p;
  p.min_pairs = 10;
  p.pair_gate_angle_fine = 0.5;
  p.pair_gate_distance_fine = 0.2;
  const auto r = drive(d, p).solve();
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason.rfind("too little information", 0), 0u) << r.reason;
}

}  // namespace
