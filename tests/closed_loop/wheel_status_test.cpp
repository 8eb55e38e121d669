// The simulated field publishes each wheel's status as the Ez-Wheel motor bridge does: the
// measured rim speed in the wheel's unit at the bridge's rate, which under slip overstates how
// far the robot went over the ground.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engrais/composition/component.hpp"
#include "engrais/composition/graph.hpp"
#include "engrais/composition/host.hpp"
#include "engrais/msgs/engrais_msgs.hpp"

namespace engrais::tests {
namespace {

using composition::Context;

class StatusProbe final : public composition::Component {
 public:
  explicit StatusProbe(Context& c) {
    c.subscribe<engrais_msgs::msg::WheelStatus>(
        "left", [this](const std::shared_ptr<const engrais_msgs::msg::WheelStatus>& m) {
          left.push_back(*m);
        });
    c.subscribe<engrais_msgs::msg::WheelStatus>(
        "right", [this](const std::shared_ptr<const engrais_msgs::msg::WheelStatus>& m) {
          right.push_back(*m);
        });
    c.subscribe<engrais_msgs::msg::Pose2DStamped>(
        "truth", [this](const std::shared_ptr<const engrais_msgs::msg::Pose2DStamped>& m) {
          last_truth = *m;
        });
  }
  std::vector<engrais_msgs::msg::WheelStatus> left, right;
  engrais_msgs::msg::Pose2DStamped last_truth;
};

}  // namespace
}  // namespace engrais::tests

ENGRAIS_REGISTER_COMPONENT(engrais::tests::StatusProbe, "test::StatusProbe",
                           "records wheel status and the last true pose")

namespace engrais::tests {
namespace {

constexpr double kSpeedUnit = 0.1 / 3.6;  // the Ez-Wheel's 0.1 km/h
constexpr double kDuration = 20.0;

struct StatusRun {
  std::vector<engrais_msgs::msg::WheelStatus> left, right;
  double true_distance = 0.0;  // straight ahead, so x is the distance
};

StatusRun drive_straight(const std::string& profile) {
  const std::string yaml =
      "graph: {name: wheel_status, seed: 4, clock: virtual, duration: " +
      std::to_string(kDuration) +
      "}\n"
      "components:\n"
      "  - name: field\n"
      "    type: engrais::SimulatedField\n"
      "    parameters: {field: engrais1, profile: " +
      profile +
      ", start: {x: -30.0}}\n"  // far from every plant: nothing to crush or scan
      "    remap: {wheel_command: /wheels/command, left_status: /wheels/left/status, "
      "right_status: /wheels/right/status, truth: /sim/truth}\n"
      "  - {name: drive, type: engrais::ScriptedDrive, parameters: {left: 0.2, right: 0.2}, "
      "remap: {wheel_command: /wheels/command}}\n"
      "  - {name: probe, type: test::StatusProbe, remap: {left: /wheels/left/status, right: "
      "/wheels/right/status, truth: /sim/truth}}\n";
  composition::HostOptions options;
  options.log_sink = std::make_shared<composition::MemorySink>();
  composition::Host host(composition::parse_graph(yaml, "wheel_status.yaml"), options);
  host.run();
  const auto* probe = dynamic_cast<StatusProbe*>(host.find_component("probe"));
  EXPECT_NE(probe, nullptr);
  if (probe == nullptr) return {};
  return {probe->left, probe->right, probe->last_truth.pose().x() + 30.0};
}

double odometry_distance(const StatusRun& run) {
  double d = 0.0;
  for (std::size_t i = 0; i < run.left.size() && i < run.right.size(); ++i)
    d += 0.5 * (run.left[i].speed() + run.right[i].speed()) * 0.25;
  return d;
}

TEST(WheelStatus, IsPublishedAsTheMotorBridgeDoes) {
  const StatusRun run = drive_straight("realistic");
  // 4 Hz from the first step: t = 0, 0.25, ..., 20 s.
  ASSERT_EQ(run.left.size(), 81U);
  ASSERT_EQ(run.right.size(), 81U);
  for (std::size_t i = 0; i < run.left.size(); ++i) {
    const auto& m = run.left[i];
    EXPECT_EQ(m.wheel(), "left");
    EXPECT_EQ(m.header().frame_id(), "left_wheel");
    EXPECT_EQ(run.right[i].wheel(), "right");
    const double t = composition::to_seconds(composition::from_stamp(m.header().stamp()));
    EXPECT_NEAR(t, i == 0 ? 0.005 : 0.25 * static_cast<double>(i), 1e-9) << "status " << i;
    EXPECT_NEAR(m.speed() / kSpeedUnit, std::round(m.speed() / kSpeedUnit), 1e-9);
    EXPECT_TRUE(std::isnan(m.battery_voltage()));
    EXPECT_TRUE(std::isnan(m.battery_percent()));
  }
  // 0.2 m/s is 0.72 km/h, sent as 0.7 km/h, held by the wheel to about 2 cm/s.
  EXPECT_NEAR(run.left.back().speed(), 7 * kSpeedUnit, 0.08);
}

TEST(WheelStatus, OverstatesTheDistanceUnderSlipAndMatchesItWithout) {
  const StatusRun perfect = drive_straight("perfect");
  const StatusRun realistic = drive_straight("realistic");
  ASSERT_GT(perfect.true_distance, 3.5);
  // Exact odometry sampled at 4 Hz misses only the first quarter second's spin-up.
  EXPECT_NEAR(odometry_distance(perfect) / perfect.true_distance, 1.0, 0.01);
  // 3 % mean slip: the wheels turned about 3 % further than the robot went.
  const double ratio = realistic.true_distance / odometry_distance(realistic);
  EXPECT_NEAR(ratio, 0.97, 0.015);
}

}  // namespace
}  // namespace engrais::tests
