// The row selector's mount check on the bus: /nav/mount_check every period, and one warning (not
// one per period) while the lidars disagree.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "engrais/components/conversions.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "support/component_rig.hpp"

namespace engrais {
namespace {

using engrais_msgs::msg::LineSet;
using engrais_msgs::msg::MountCheck;

// The rows y = +-0.5, +-1.5 of the robot frame seen by a lidar truly mounted at `mount`, whose
// line sets are in `frame`.
LineSet rows_seen_from(const geometry::Pose2& mount, const std::string& frame,
                       composition::Time stamp) {
  LineSet m;
  m.header(components::make_header(stamp, frame));
  for (const double row : {-1.5, -0.5, 0.5, 1.5}) {
    const double qx = (row - mount.y) * std::sin(mount.yaw);
    const double qy = (row - mount.y) * std::cos(mount.yaw);
    geometry::Line l;
    l.slope = std::tan(-mount.yaw);
    l.intercept = qy - l.slope * qx;
    l.x_min = 0.3;
    l.x_max = 3.5;
    l.support = 20;
    m.lines().push_back(components::to_message(l));
  }
  return m;
}

struct CheckRun {
  std::vector<MountCheck> checks;
  std::size_t warnings = 0;
};

// Without odometry the check counts the cruise speed, 0.2 m/s: valid after 10 m (50 s).
CheckRun drive(const geometry::Pose2& back_mount, double seconds,
               const std::string& parameters = "{period: 0.25}") {
  testing::ComponentRig rig;
  CheckRun run;
  rig.context("probe").subscribe<MountCheck>("/nav/mount_check",
                                             [&](const auto& m) { run.checks.push_back(*m); });
  auto selector = rig.make("engrais::RowSelector", "selector", parameters,
                           {{"front_lines", "/front/lines"},
                            {"back_lines", "/back/lines"},
                            {"selection", "/nav/selection"},
                            {"mount_check", "/nav/mount_check"}});
  auto& lidars = rig.context("findlines");
  const auto front = lidars.publisher<LineSet>("/front/lines");
  const auto back = lidars.publisher<LineSet>("/back/lines");
  for (int i = 0; i < static_cast<int>(seconds * 40.0); ++i) {
    front.publish(rows_seen_from({0.5, 0.0, 0.0}, "sick_front_link", rig.now()));
    back.publish(rows_seen_from(back_mount, "sick_back_link", rig.now()));
    rig.run_for(std::chrono::milliseconds(25));
  }
  for (const auto& e : rig.log->entries())
    if (e.level == composition::LogLevel::kWarn && e.text.find("disagree") != std::string::npos)
      ++run.warnings;
  return run;
}

TEST(MountCheckComponent, ALidarOffItsMountIsPublishedAndWarnedOnce) {
  const auto run = drive({-0.5, 0.05, std::numbers::pi}, 80.0);
  ASSERT_EQ(run.checks.size(), 320u);  // one per period
  const MountCheck& last = run.checks.back();
  EXPECT_TRUE(last.valid());
  EXPECT_TRUE(last.exceeded());
  EXPECT_NEAR(last.offset(), 0.05, 1e-6);  // front minus back at the robot centre
  EXPECT_NEAR(last.angle(), 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(last.offset_threshold(), 0.03);
  EXPECT_EQ(last.pairs(), 40u);
  EXPECT_FALSE(run.checks.front().valid());
  // Exceeded from 12 m (10 m to be valid, 2 m beyond the threshold) for the last 20 s: one line,
  // its repeats counted, not one line per period.
  EXPECT_EQ(run.warnings, 1u);
}

TEST(MountCheckComponent, TrueMountsRaiseNothing) {
  const auto run = drive({-0.5, 0.0, std::numbers::pi}, 60.0);
  ASSERT_FALSE(run.checks.empty());
  EXPECT_TRUE(run.checks.back().valid());
  EXPECT_FALSE(run.checks.back().exceeded());
  EXPECT_NEAR(run.checks.back().offset(), 0.0, 1e-6);
  EXPECT_EQ(run.warnings, 0u);
}

TEST(MountCheckComponent, TheOldTimeConstantIsRefusedWithTheReason) {
  try {
    drive({-0.5, 0.0, std::numbers::pi}, 1.0, "{period: 0.25, mount_check: {time_constant: 30}}");
    FAIL() << "time_constant accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("distance_constant"), std::string::npos) << e.what();
  }
}

TEST(MountCheckComponent, ThresholdsComeFromTheGraph) {
  // 5 cm of back offset under a 6 cm threshold: measured, not exceeded.
  const auto run = drive({-0.5, 0.05, std::numbers::pi}, 80.0,
                         "{period: 0.25, mount_check: {offset_threshold: 0.06, min_distance: 4}}");
  ASSERT_FALSE(run.checks.empty());
  EXPECT_TRUE(run.checks.back().valid());
  EXPECT_FALSE(run.checks.back().exceeded());
  EXPECT_NEAR(run.checks.back().offset(), 0.05, 1e-6);
  EXPECT_DOUBLE_EQ(run.checks.back().offset_threshold(), 0.06);
  EXPECT_EQ(run.warnings, 0u);
}

}  // namespace
}  // namespace engrais
