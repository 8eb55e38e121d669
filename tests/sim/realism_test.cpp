// The imperfections of the realistic world: slip, command and odometry rounding, dropped lidar
// returns, mount errors, the wheel status rate, and the profiles that switch them.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "engrais/sim/lidar.hpp"
#include "engrais/sim/profile.hpp"
#include "engrais/sim/robot.hpp"
#include "engrais/sim/simulation.hpp"

namespace es = engrais::sim;

namespace {

constexpr double kSpeedUnit = 0.1 / 3.6;  // the Ez-Wheel's 0.1 km/h

const std::filesystem::path kFields = ENGRAIS_FIELDS_DIR;

bool is_multiple(double value, double unit) {
  return std::abs(value / unit - std::round(value / unit)) < 1e-9;
}

es::Field wall_of_stems() {
  es::Field f;
  for (int i = -40; i <= 40; ++i) f.plants.push_back({1.5, 0.02 * i, es::PlantKind::crop, 0.01});
  return f;
}

}  // namespace

TEST(Slip, MeanSlipShortensTheGroundSpeedButNotTheMeasuredOne) {
  es::RobotParams p;
  p.time_constant = 0.0;
  p.max_wheel_accel = 0.0;
  p.slip_mean = 0.05;
  es::DiffDriveRobot robot(p);
  std::mt19937_64 rng(1);
  robot.set_command({0.5, 0.5});
  for (int i = 0; i < 200; ++i) robot.step(0.005, &rng);  // 1 s
  EXPECT_NEAR(robot.pose().x, 0.475, 1e-9);
  EXPECT_DOUBLE_EQ(robot.wheel_speeds().left, 0.5);
  EXPECT_DOUBLE_EQ(robot.ground_speeds().left, 0.475);
  EXPECT_DOUBLE_EQ(robot.measured_speeds().right, 0.5);
}

TEST(Slip, IsASlowProcessWithTheConfiguredMeanAndSpread) {
  es::RobotParams p;
  p.slip_mean = 0.03;
  p.slip_sigma = 0.02;
  p.slip_correlation_time = 1.0;
  es::DiffDriveRobot robot(p);
  std::mt19937_64 rng(5);
  robot.set_command({0.3, 0.3});
  std::vector<double> left, right;
  for (int i = 0; i < 400 * 200; ++i) {  // 400 s, 400 correlation times
    robot.step(0.005, &rng);
    left.push_back(robot.slip().left);
    right.push_back(robot.slip().right);
  }
  const auto mean = [](const std::vector<double>& v) {
    return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  };
  const auto sd = [&](const std::vector<double>& v) {
    const double m = mean(v);
    double s = 0.0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / static_cast<double>(v.size()));
  };
  EXPECT_NEAR(mean(left), 0.03, 0.005);
  EXPECT_NEAR(mean(right), 0.03, 0.005);
  EXPECT_NEAR(sd(left), 0.02, 0.004);
  // Correlated over about a second: 1 s apart the correlation is about exp(-1), 10 s apart ~0.
  const auto correlation = [&](const std::vector<double>& v, std::size_t lag) {
    const double m = mean(v), var = sd(v) * sd(v);
    double s = 0.0;
    for (std::size_t i = lag; i < v.size(); ++i) s += (v[i] - m) * (v[i - lag] - m);
    return s / static_cast<double>(v.size() - lag) / var;
  };
  EXPECT_NEAR(correlation(left, 200), std::exp(-1.0), 0.1);
  EXPECT_NEAR(correlation(left, 2000), 0.0, 0.15);
  // Each wheel has its own process.
  EXPECT_NE(left.back(), right.back());
}

TEST(Slip, BadParametersNameThemselves) {
  es::RobotParams p;
  p.slip_mean = 1.0;
  EXPECT_THROW(es::DiffDriveRobot{p}, std::invalid_argument);
  p.slip_mean = 0.0;
  p.odometry_resolution = -1.0;
  try {
    es::DiffDriveRobot robot(p);
    FAIL() << "a negative odometry_resolution was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("odometry_resolution"), std::string::npos);
  }
}

TEST(WheelSpeeds, CommandsAndOdometryAreRoundedToTheWheelsUnit) {
  es::RobotParams p;
  p.time_constant = 0.0;
  p.max_wheel_accel = 0.0;
  p.command_resolution = kSpeedUnit;
  p.odometry_resolution = kSpeedUnit;
  es::DiffDriveRobot robot(p);
  robot.set_command({0.1, -0.22});
  EXPECT_NEAR(robot.command().left, 4 * kSpeedUnit, 1e-12);    // 0.36 km/h -> 0.4
  EXPECT_NEAR(robot.command().right, -8 * kSpeedUnit, 1e-12);  // -0.792 km/h -> -0.8
  p.command_resolution = 0.0;
  p.time_constant = 0.05;
  es::DiffDriveRobot smooth(p);
  smooth.set_command({0.2, 0.2});
  for (int i = 0; i < 5; ++i) smooth.step(0.005);
  const double rim = smooth.wheel_speeds().left;
  EXPECT_FALSE(is_multiple(rim, kSpeedUnit));
  EXPECT_TRUE(is_multiple(smooth.measured_speeds().left, kSpeedUnit));
  EXPECT_LE(std::abs(smooth.measured_speeds().left - rim), kSpeedUnit / 2 + 1e-12);
  EXPECT_EQ(es::quantise(0.123, 0.0), 0.123);
}

TEST(Lidar, DroppedReturnsAreInfiniteAndLeaveTheOthersUntouched) {
  const es::PlantIndex index(wall_of_stems());
  es::LidarParams p = es::front_lidar_params();
  es::Lidar clean(p);
  p.dropout_probability = 0.2;
  es::Lidar dropping(p);
  std::size_t returns = 0, dropped = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    std::mt19937_64 noise_a(seed), noise_b(seed), dropouts(seed + 100);
    es::LaserScan a, b;
    clean.scan(index, {}, 0.0, &noise_a, a);
    dropping.scan(index, {}, 0.0, &noise_b, b, &dropouts);
    for (std::size_t i = 0; i < a.ranges.size(); ++i) {
      if (std::isinf(a.ranges[i])) {
        EXPECT_TRUE(std::isinf(b.ranges[i])) << "beam " << i;
        continue;
      }
      ++returns;
      if (std::isinf(b.ranges[i])) {
        EXPECT_GT(b.ranges[i], 0.0F);
        ++dropped;
      } else {
        EXPECT_EQ(a.ranges[i], b.ranges[i]) << "beam " << i;  // same noise draws
      }
    }
  }
  ASSERT_GT(returns, 1000U);
  EXPECT_NEAR(static_cast<double>(dropped) / static_cast<double>(returns), 0.2, 0.03);
  p.dropout_probability = 1.5;
  EXPECT_THROW(es::Lidar{p}, std::invalid_argument);
}

TEST(Simulation, WheelStatusComesAtItsRateWithTheMeasuredSpeeds) {
  es::SimulationParams params;
  es::apply_profile("realistic", params);
  params.seed = 3;
  es::Simulation sim(es::load_field("engrais1", kFields), params);
  sim.set_command({0.2, 0.25});
  std::vector<double> times;
  while (sim.time() < 2.0 - 1e-9) {
    sim.step();
    if (!sim.wheel_status_fired()) continue;
    times.push_back(sim.time());
    EXPECT_TRUE(is_multiple(sim.wheel_status().left, kSpeedUnit));
    EXPECT_EQ(sim.wheel_status().right, sim.robot().measured_speeds().right);
  }
  ASSERT_EQ(times.size(), 9U);  // 4 Hz: at 0 (the first step) and every 0.25 s up to 2 s
  EXPECT_NEAR(times[1], 0.25, 1e-9);
  EXPECT_NEAR(times.back(), 2.0, 1e-9);
  // By 2 s the wheels run at their noisy commands, and slip puts the robot behind its odometry.
  EXPECT_NEAR(sim.wheel_status().right, 0.25, 0.08);
  EXPECT_LT(sim.pose().x, 2.0 * 0.225);
}

TEST(Simulation, MountErrorsAreASeededDrawWithinTheirBounds) {
  es::SimulationParams params;
  params.mount_error = {0.03, 0.05};
  const es::Field field = es::load_field("engrais1", kFields);
  const auto mounts = [&](std::uint64_t seed) {
    params.seed = seed;
    es::Simulation sim(field, params);
    return std::vector<engrais::geometry::Pose2>{sim.lidar(0).mount, sim.lidar(1).mount};
  };
  const auto a = mounts(1), b = mounts(1), c = mounts(2);
  const es::LidarParams nominal[] = {es::front_lidar_params(), es::back_lidar_params()};
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].yaw, b[i].yaw);
    EXPECT_NE(a[i].y, c[i].y);
    EXPECT_NE(a[i].y, nominal[i].mount.y);
    EXPECT_LE(std::abs(a[i].x - nominal[i].mount.x), 0.03);
    EXPECT_LE(std::abs(a[i].y - nominal[i].mount.y), 0.03);
    EXPECT_LE(std::abs(a[i].yaw - nominal[i].mount.yaw), 0.05);
  }
  params.mount_error = {};
  params.seed = 1;
  es::Simulation exact(field, params);
  EXPECT_EQ(exact.lidar(0).mount.y, 0.0);
  params.mount_error.yaw = -0.1;
  EXPECT_THROW(es::Simulation(field, params), std::invalid_argument);
}

TEST(Profile, PerfectIsTheIdealWorldAndRealisticIsNot) {
  es::SimulationParams perfect, realistic;
  es::apply_profile("perfect", perfect);
  es::apply_profile("realistic", realistic);
  EXPECT_EQ(perfect.robot.slip_mean, 0.0);
  EXPECT_EQ(perfect.robot.slip_sigma, 0.0);
  EXPECT_EQ(perfect.robot.command_noise_sigma, 0.0);
  EXPECT_EQ(perfect.robot.odometry_resolution, 0.0);
  EXPECT_EQ(perfect.lidars.at(0).dropout_probability, 0.0);
  EXPECT_EQ(perfect.lidars.at(0).noise_sigma, 0.01);  // kept: the world the results were made in
  EXPECT_GT(realistic.robot.slip_mean, 0.0);
  EXPECT_GT(realistic.robot.slip_sigma, 0.0);
  EXPECT_GT(realistic.robot.command_noise_sigma, 0.0);
  EXPECT_NEAR(realistic.robot.odometry_resolution, kSpeedUnit, 1e-15);
  EXPECT_GT(realistic.lidars.at(1).dropout_probability, 0.0);
  EXPECT_EQ(realistic.lidars.at(1).noise_sigma, 0.02);
  EXPECT_EQ(realistic.mount_error.offset, 0.0);  // navigation does not calibrate yet
  EXPECT_EQ(es::profile_names(), (std::vector<std::string>{"realistic", "perfect"}));
  try {
    es::apply_profile("noisy", perfect);
    FAIL() << "an unknown profile was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'noisy'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("realistic"), std::string::npos);
  }
}

TEST(Simulation, EachEffectDrawsFromItsOwnEngine) {
  // Dropping lidar returns must not change the robot's slip or command noise, nor the range
  // noise of the returns that stay: each effect has its own engine.
  const es::Field field = es::load_field("engrais2", kFields);
  es::SimulationParams with;
  es::apply_profile("realistic", with);
  with.seed = 9;
  es::SimulationParams without = with;
  for (auto& l : without.lidars) l.dropout_probability = 0.0;
  es::Simulation a(field, with), b(field, without);
  std::size_t dropped = 0;
  for (int i = 0; i < 400; ++i) {
    if (i % 50 == 0) {
      a.set_command({0.3, 0.31});
      b.set_command({0.3, 0.31});
    }
    a.step();
    b.step();
    ASSERT_EQ(a.pose().x, b.pose().x) << "step " << i;
    ASSERT_EQ(a.pose().yaw, b.pose().yaw) << "step " << i;
    for (std::size_t k : a.fired()) {
      const auto& ra = a.scan(k).ranges;
      const auto& rb = b.scan(k).ranges;
      for (std::size_t j = 0; j < ra.size(); ++j) {
        if (std::isinf(ra[j]) && !std::isinf(rb[j])) {
          ++dropped;
        } else {
          ASSERT_EQ(ra[j], rb[j]) << "step " << i << ", lidar " << k << ", beam " << j;
        }
      }
    }
  }
  EXPECT_GT(dropped, 10U);
}
