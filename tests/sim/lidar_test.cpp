#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "engrais/sim/lidar.hpp"

namespace es = engrais::sim;
using engrais::geometry::Pose2;

namespace {

es::Field field_of(std::vector<es::Plant> plants) {
  es::Field f;
  f.plants = std::move(plants);
  return f;
}

es::LidarParams noiseless(es::LidarParams p) {
  p.noise_sigma = 0.0;
  return p;
}

// Beam whose angle is closest to `a`.
std::size_t beam_at(const es::Lidar& l, double a) {
  return static_cast<std::size_t>(std::lround((a - l.params().angle_min) / l.angle_increment()));
}

}  // namespace

TEST(Lidar, ScanLayoutMatchesTheSick) {
  const es::PlantIndex index(field_of({{10, 10, es::PlantKind::crop, 0.02}}));
  es::LaserScan scan;
  es::Lidar l(es::front_lidar_params());
  l.scan(index, {}, 1.25, nullptr, scan);
  EXPECT_EQ(scan.ranges.size(), 360U);
  EXPECT_EQ(scan.intensities.size(), 360U);
  EXPECT_FLOAT_EQ(scan.angle_min, static_cast<float>(-std::numbers::pi / 2));
  EXPECT_FLOAT_EQ(scan.angle_max, static_cast<float>(std::numbers::pi / 2));
  EXPECT_FLOAT_EQ(scan.angle_increment, static_cast<float>(std::numbers::pi / 359));
  EXPECT_FLOAT_EQ(scan.range_min, 0.1F);
  EXPECT_FLOAT_EQ(scan.range_max, 4.0F);
  EXPECT_FLOAT_EQ(scan.scan_time, 1.0F / 40.0F);
  EXPECT_EQ(scan.stamp, 1.25);
  EXPECT_EQ(scan.frame_id, "sick_front_link");
  EXPECT_EQ(es::back_lidar_params().mount.x, -0.5);
  EXPECT_DOUBLE_EQ(es::back_lidar_params().mount.yaw, std::numbers::pi);
}

TEST(Lidar, ExactRangeToOnePlant) {
  // Plant straight ahead of the front sensor (at x = 0.5), on beam 180's direction.
  es::Lidar lidar(noiseless(es::front_lidar_params()));
  const double a = -std::numbers::pi / 2 + 180 * std::numbers::pi / 359;
  const double d = 2.0;
  const es::PlantIndex index(
      field_of({{0.5 + d * std::cos(a), d * std::sin(a), es::PlantKind::crop, 0.02}}));
  es::LaserScan scan;
  lidar.scan(index, {}, 0.0, nullptr, scan);
  EXPECT_NEAR(scan.ranges[180], d - 0.02, 1e-6);
  // The neighbouring beams pass 2 m * 0.0087 rad = 1.7 cm off centre: a chord of the circle.
  const double off = d * std::sin(std::numbers::pi / 359);
  const double chord = d * std::cos(std::numbers::pi / 359) - std::sqrt(0.02 * 0.02 - off * off);
  EXPECT_NEAR(scan.ranges[179], chord, 1e-6);
  EXPECT_NEAR(scan.ranges[181], chord, 1e-6);
  int hits = 0;
  for (float r : scan.ranges) hits += std::isfinite(r) ? 1 : 0;
  EXPECT_EQ(hits, 3);
}

TEST(Lidar, RobotPoseMovesTheSensor) {
  es::Lidar lidar(noiseless(es::front_lidar_params()));
  const es::PlantIndex index(field_of({{3.0, 4.0, es::PlantKind::crop, 0.02}}));
  // Robot at (3, 1) facing +y: the sensor sits at (3, 1.5), the plant 2.5 m straight ahead.
  es::LaserScan scan;
  lidar.scan(index, {3.0, 1.0, std::numbers::pi / 2}, 0.0, nullptr, scan);
  const std::size_t centre = beam_at(lidar, 0.0);
  const double off = std::abs(-std::numbers::pi / 2 + centre * lidar.angle_increment());
  EXPECT_NEAR(scan.ranges[centre],
              2.5 * std::cos(off) - std::sqrt(0.0004 - std::pow(2.5 * std::sin(off), 2)), 1e-5);
}

TEST(Lidar, NearerPlantOccludes) {
  es::Lidar lidar(noiseless(es::front_lidar_params()));
  const es::PlantIndex index(
      field_of({{3.5, 0.0, es::PlantKind::weed, 0.02}, {1.5, 0.0, es::PlantKind::crop, 0.02}}));
  es::LaserScan scan;
  lidar.scan(index, {}, 0.0, nullptr, scan);
  float nearest = std::numeric_limits<float>::infinity();
  for (float r : scan.ranges) nearest = std::min(nearest, r);
  // No beam points exactly along x (359 intervals): the two central beams are pi/718 off.
  const double off = std::numbers::pi / 718;
  EXPECT_NEAR(nearest, std::cos(off) - std::sqrt(0.0004 - std::pow(std::sin(off), 2)), 1e-6);
  for (float r : scan.ranges) {
    if (std::isfinite(r)) {
      EXPECT_LT(r, 1.0F);  // the far plant is completely hidden
    }
  }
}

TEST(Lidar, NothingBeyondRangeMax) {
  es::Lidar lidar(noiseless(es::front_lidar_params()));
  // Surface at 4.01 m from the sensor: out of range.
  const es::PlantIndex index(field_of({{0.5 + 4.03, 0.0, es::PlantKind::crop, 0.02}}));
  es::LaserScan scan;
  lidar.scan(index, {}, 0.0, nullptr, scan);
  for (float r : scan.ranges) EXPECT_TRUE(std::isinf(r) && r > 0);
  // ...and closer than range_min is not seen either.
  const es::PlantIndex close(field_of({{0.5 + 0.07, 0.0, es::PlantKind::crop, 0.02}}));
  lidar.scan(close, {}, 0.0, nullptr, scan);
  for (float r : scan.ranges) EXPECT_TRUE(std::isinf(r));
}

TEST(Lidar, BackLidarFrame) {
  es::Lidar lidar(noiseless(es::back_lidar_params()));
  // Plant 1 m behind the back sensor and 1 m to the robot's right (y = -1): in the back
  // sensor's frame (facing -x) that is 1 m ahead and 1 m to its left, bearing +45 degrees.
  const es::PlantIndex index(field_of({{-1.5, -1.0, es::PlantKind::crop, 0.02}}));
  es::LaserScan scan;
  lidar.scan(index, {}, 0.0, nullptr, scan);
  std::size_t best = 0;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    if (scan.ranges[i] < scan.ranges[best]) best = i;
  }
  ASSERT_TRUE(std::isfinite(scan.ranges[best]));
  const double angle = scan.angle_min + best * scan.angle_increment;
  EXPECT_NEAR(angle, std::numbers::pi / 4, scan.angle_increment);
  const double d = std::sqrt(2.0), off = angle - std::numbers::pi / 4;
  EXPECT_NEAR(scan.ranges[best],
              d * std::cos(off) - std::sqrt(0.0004 - std::pow(d * std::sin(off), 2)), 1e-6);
  // A plant in front of the robot is invisible to the back lidar.
  const es::PlantIndex front(field_of({{1.5, 0.0, es::PlantKind::crop, 0.02}}));
  lidar.scan(front, {}, 0.0, nullptr, scan);
  for (float r : scan.ranges) EXPECT_TRUE(std::isinf(r));
}

TEST(Lidar, NoiseIsSeededAndHasTheConfiguredSigma) {
  const es::LidarParams params = es::front_lidar_params();
  ASSERT_EQ(params.noise_sigma, 0.01);
  es::Lidar lidar(params);
  std::vector<es::Plant> plants;
  for (int i = 0; i < 20; ++i)
    plants.push_back({1.0 + 0.1 * i, -1.0 + 0.1 * i, es::PlantKind::crop, 0.02});
  const es::PlantIndex index(field_of(plants));
  es::Lidar exact(noiseless(params));
  es::LaserScan a, b, c, ref;
  std::mt19937_64 r1(7), r2(7), r3(8);
  lidar.scan(index, {}, 0.0, &r1, a);
  lidar.scan(index, {}, 0.0, &r2, b);
  lidar.scan(index, {}, 0.0, &r3, c);
  exact.scan(index, {}, 0.0, nullptr, ref);
  EXPECT_EQ(a.ranges, b.ranges);  // the same seed draws the same noise
  EXPECT_NE(a.ranges, c.ranges);  // another seed draws other noise
  // Over 40 scans (about a thousand returns) the error's RMS is sigma within 10 % (more than
  // four standard errors) and its mean is within 0.1 sigma of zero.
  double sq = 0.0, sum = 0.0;
  int n = 0;
  for (int scan = 0; scan < 40; ++scan) {
    if (scan > 0) lidar.scan(index, {}, 0.0, &r1, a);
    for (std::size_t i = 0; i < ref.ranges.size(); ++i) {
      if (!std::isfinite(ref.ranges[i])) continue;
      const double e = a.ranges[i] - ref.ranges[i];
      sq += e * e;
      sum += e;
      ++n;
    }
  }
  ASSERT_GT(n, 800);
  EXPECT_NEAR(std::sqrt(sq / n), params.noise_sigma, 0.1 * params.noise_sigma) << n << " returns";
  EXPECT_NEAR(sum / n, 0.0, 0.1 * params.noise_sigma);
}

TEST(Lidar, BadParametersAreNamed) {
  es::LidarParams p;
  p.beam_count = 1;
  EXPECT_THROW(es::Lidar{p}, std::invalid_argument);
  p = {};
  p.range_max = 0.05;
  try {
    es::Lidar l(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("range_max"), std::string::npos);
  }
}

TEST(Lidar, FullCircleScannerWrapsAround) {
  es::LidarParams p = noiseless(es::front_lidar_params());
  p.mount = {};
  p.angle_min = 0.0;
  p.angle_max = 2 * std::numbers::pi * 359.0 / 360.0;
  es::Lidar lidar(p);
  const es::PlantIndex index(field_of({{0.5, 0.0, es::PlantKind::crop, 0.02}}));
  es::LaserScan scan;
  lidar.scan(index, {}, 0.0, nullptr, scan);
  EXPECT_NEAR(scan.ranges[0], 0.48, 1e-6);
  EXPECT_TRUE(std::isfinite(scan.ranges[1]));
  EXPECT_TRUE(std::isfinite(scan.ranges[359]));  // just below 2 pi, i.e. just right of ahead
  EXPECT_TRUE(std::isfinite(scan.ranges[358]));
  EXPECT_TRUE(std::isinf(scan.ranges[180]));
}
