// Closed-loop runs of the whole navigator on the tiny kinematic field of mini_field.hpp.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <string>

#include "engrais/navigation/navigator.hpp"
#include "mini_field.hpp"

namespace nav = engrais::navigation;

namespace {

struct RunResult {
  std::string final_state;
  std::size_t lane = 0;
  int crushed = 0;
  double y = 0.0, t = 0.0;
  std::set<int> lanes_driven;  // lanes where the robot drove at least 2 m inside the rows
  std::string log;
};

RunResult run(double spacing, std::uint64_t seed, double row_length = 6.0, double noise = 0.01) {
  minifield::Field field;
  field.spacing = spacing;
  field.x_end = row_length;
  const auto plants = field.plants();
  nav::NavigatorParams p;
  p.fuzzy.fll_path = std::string(ENGRAIS_LAUNCH_CFG_DIR) + "/fuzzy/engrais_controller.fll";
  RunResult res;
  nav::Navigator navigator(p, [&res](std::string_view m) { res.log += std::string(m) + "\n"; });
  std::mt19937_64 rng(seed);
  minifield::Robot robot;
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  robot.y = jitter(rng);
  robot.yaw = 0.5 * jitter(rng);
  nav::WheelCommand cmd;
  std::set<int> crushed_ids;
  std::map<int, double> inside;  // lane -> distance driven inside the rows
  const double dt = 0.01;
  double t = 0.0;
  for (int cycle = 0; cycle < 4000; ++cycle) {
    for (int k = 0; k < 25; ++k) {
      const double x0 = robot.x;
      minifield::integrate(robot, cmd, dt);
      t += dt;
      if (robot.x > field.x_start + 0.6 && robot.x < field.x_end - 0.6)
        inside[static_cast<int>(std::lround(robot.y / spacing))] += std::abs(robot.x - x0);
      if (k % 5 == 0) {
        const double c = std::cos(robot.yaw), s = std::sin(robot.yaw);
        for (std::size_t i = 0; i < plants.size(); ++i) {
          const double dx = plants[i].x - robot.x, dy = plants[i].y - robot.y;
          if (std::abs(c * dx + s * dy) <= 0.55 + field.plant_radius &&
              std::abs(-s * dx + c * dy) <= 0.2 + field.plant_radius)
            crushed_ids.insert(static_cast<int>(i));
        }
      }
    }
    navigator.add_lines(
        nav::LidarId::Front, t,
        minifield::lidar_lines(field, plants, robot, p.fusion.front_pose, rng, noise));
    navigator.add_lines(
        nav::LidarId::Back, t,
        minifield::lidar_lines(field, plants, robot, p.fusion.back_pose, rng, noise));
    const auto out = navigator.step(t);
    cmd = out.command;
    res.final_state = out.nav.state;
    res.lane = out.nav.lane;
    if (out.nav.state == "End" || out.nav.state == "Lost") break;
  }
  res.crushed = static_cast<int>(crushed_ids.size());
  res.y = robot.y;
  res.t = t;
  for (const auto& [lane, dist] : inside)
    if (dist > 2.0) res.lanes_driven.insert(lane);
  return res;
}

class ClosedLoop : public ::testing::TestWithParam<double> {};

TEST_P(ClosedLoop, DrivesAllFiveLanesWithoutCrushing) {
  const double spacing = GetParam();
  for (std::uint64_t seed : {1u, 2u}) {
    const auto r = run(spacing, seed);
    SCOPED_TRACE("D = " + std::to_string(spacing) + ", seed " + std::to_string(seed) + "\n" +
                 r.log);
    if (std::getenv("NAV_DEBUG"))
      std::printf("%s t=%.1f y=%.3f crushed=%d\n", r.log.c_str(), r.t, r.y, r.crushed);
    EXPECT_EQ(r.final_state, "End");
    EXPECT_EQ(r.lane, 4u);
    EXPECT_EQ(r.crushed, 0);
    EXPECT_EQ(r.lanes_driven, (std::set<int>{0, 1, 2, 3, 4}));
    EXPECT_NEAR(r.y, 4 * spacing, 0.2);
  }
}

INSTANTIATE_TEST_SUITE_P(RowSpacings, ClosedLoop, ::testing::Values(1.0, 1.25, 1.5));

}  // namespace
