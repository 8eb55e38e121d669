// engrais::RowFsm obeys what stands outside the state machine: the heartbeat and the e-stop, the
// drive mode (manual pauses, automatic restarts, also out of End), a flat battery, one lidar lost.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "engrais/components/navigation_conversions.hpp"
#include "engrais/msgs/diagnostic_msgs.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "support/component_rig.hpp"
#include "test_helpers.hpp"

namespace engrais {
namespace {

using engrais_msgs::msg::ControlInputs;
using engrais_msgs::msg::NavState;
using engrais_msgs::msg::RowSelection;
using engrais_msgs::msg::WheelCommand;
using std::chrono::milliseconds;

const std::map<std::string, std::string> kRemaps{{"selection", "/nav/selection"},
                                                 {"control_inputs", "/nav/control_inputs"},
                                                 {"lane_command", "/nav/lane_command"},
                                                 {"wheel_command", "/wheels/command"},
                                                 {"state", "/nav/state"}};

// The FSM's remaps with those of the guard a test turns on (an unused remap is an error).
std::map<std::string, std::string> with(std::map<std::string, std::string> more) {
  more.insert(kRemaps.begin(), kRemaps.end());
  return more;
}

RowSelection tracking(composition::Time stamp, double x_min = -3.0, double x_max = 3.0) {
  RowSelection m = components::to_message(
      navtest::selection(navtest::rows(1.2, 0.0, 0.0, x_min, x_max), 1.2), {});
  m.header(components::make_header(stamp, "base_link"));
  return m;
}

struct Rig {
  testing::ComponentRig rig;
  std::unique_ptr<composition::Component> fsm;
  std::vector<WheelCommand> wheels;
  std::vector<NavState> states;
  std::vector<ControlInputs> inputs;
  composition::Publisher<RowSelection> selection;
  composition::Publisher<WheelCommand> answer;
  double t = 0.0;

  Rig(const std::string& params, const std::map<std::string, std::string>& remaps) {
    auto& probe = rig.context("probe");
    probe.subscribe<WheelCommand>("/wheels/command",
                                  [this](const auto& m) { wheels.push_back(*m); });
    probe.subscribe<NavState>("/nav/state", [this](const auto& m) { states.push_back(*m); });
    probe.subscribe<ControlInputs>("/nav/control_inputs",
                                   [this](const auto& m) { inputs.push_back(*m); });
    fsm = rig.make("engrais::RowFsm", "fsm", params, remaps);
    selection = rig.context("selector").publisher<RowSelection>("/nav/selection");
    answer = rig.context("fuzzy").publisher<WheelCommand>("/nav/lane_command");
  }
  // One 250 ms period at the rig's clock; a request is answered with a straight drive.
  void period(double x_min = -3.0, double x_max = 3.0) {
    rig.run_for(milliseconds(250));
    const std::size_t asked = inputs.size();
    selection.publish(tracking(rig.now(), x_min, x_max));
    rig.executor.drain();
    if (inputs.size() > asked) {
      WheelCommand c;
      c.header(inputs.back().header());
      c.left(0.2);
      c.right(0.2);
      answer.publish(c);
      rig.executor.drain();
    }
  }
  double left() const { return wheels.back().left(); }
  const std::string& reason() const { return states.back().reason(); }
};

TEST(RowFsmGuards, TheEmergencyStopAndALostHeartbeatStopNavigationsOutput) {
  Rig f("{use_heartbeat: true, heartbeat_timeout: 0.5}",
        with({{"heartbeat", "/safety/heartbeat"}}));
  auto beat = f.rig.context("central").publisher<engrais_msgs::msg::Heartbeat>("/safety/heartbeat");
  const auto send = [&](bool emergency) {
    engrais_msgs::msg::Heartbeat h;
    h.sender("central");
    h.emergency(emergency);
    beat.publish(h);
    f.rig.executor.drain();
  };
  f.period();
  EXPECT_EQ(f.left(), 0.0) << "no heartbeat yet";
  EXPECT_NE(f.reason().find("no heartbeat"), std::string::npos) << f.reason();
  send(false);
  f.period();
  f.period();
  EXPECT_GT(f.left(), 0.1) << f.reason();
  send(true);
  f.period();
  EXPECT_EQ(f.left(), 0.0);
  EXPECT_NE(f.reason().find("emergency reported by 'central'"), std::string::npos) << f.reason();
  EXPECT_TRUE(f.rig.log->contains("navigation stopped: emergency"));
  send(false);
  f.period();
  EXPECT_GT(f.left(), 0.1) << f.reason();
  for (int i = 0; i < 3; ++i) f.period();  // 0.75 s without a heartbeat
  EXPECT_EQ(f.left(), 0.0);
  EXPECT_NE(f.reason().find("heartbeat silent"), std::string::npos) << f.reason();
}

TEST(RowFsmGuards, ManualModePausesAutomaticRestartsAndLeavesEnd) {
  Rig f("{use_mode: true, initial_mode: manual, fsm: {lanes: 1, stop_timeout: 1.0}}",
        with({{"mode", "/teleop/mode"}}));
  auto mode = f.rig.context("teleop").publisher<engrais_msgs::msg::DriveMode>("/teleop/mode");
  const auto set = [&](std::uint8_t m) {
    engrais_msgs::msg::DriveMode d;
    d.mode(m);
    mode.publish(d);
    f.rig.executor.drain();
  };
  f.period();
  EXPECT_EQ(f.left(), 0.0);
  EXPECT_EQ(f.reason(), "manual mode");
  set(engrais_msgs::msg::DriveMode_Constants::AUTOMATIC);
  f.period();
  f.period();
  EXPECT_EQ(f.states.back().state(), components::nav_state::FORWARD);
  EXPECT_GT(f.left(), 0.1);
  // The rows end behind the robot: the one lane is done, the FSM stops and ends.
  for (int i = 0; i < 12 && f.states.back().state() != components::nav_state::END; ++i)
    f.period(-6.0, -2.5);
  ASSERT_EQ(f.states.back().state(), components::nav_state::END);
  f.period();
  EXPECT_EQ(f.left(), 0.0);
  // The operator's automatic command starts a new mission from Initial.
  set(engrais_msgs::msg::DriveMode_Constants::AUTOMATIC);
  EXPECT_TRUE(f.rig.log->contains("navigation re-initialised (was End)"));
  f.period();
  EXPECT_EQ(f.states.back().state(), components::nav_state::FORWARD);
  // Manual pauses; back to automatic re-initialises (Initial, then the lane again).
  set(engrais_msgs::msg::DriveMode_Constants::MANUAL);
  f.period();
  EXPECT_EQ(f.left(), 0.0);
  EXPECT_EQ(f.reason(), "manual mode");
  EXPECT_EQ(f.states.back().state(), components::nav_state::FORWARD) << "paused, not reset";
  set(engrais_msgs::msg::DriveMode_Constants::AUTOMATIC);
  EXPECT_TRUE(f.rig.log->contains("automatic mode: navigation re-initialised"));
  f.period();
  EXPECT_EQ(f.states.back().state(), components::nav_state::FORWARD);
  EXPECT_NE(f.reason().find("Initial -> Forward"), std::string::npos) << f.reason();
}

TEST(RowFsmGuards, ABatteryBelowTheThresholdStopsTheRobotAndSaysSo) {
  Rig f("{battery_min_percent: 20}",
        with({{"left_status", "/wheels/left/status"}, {"right_status", "/wheels/right/status"}}));
  auto left =
      f.rig.context("wheels").publisher<engrais_msgs::msg::WheelStatus>("/wheels/left/status");
  engrais_msgs::msg::WheelStatus s;
  s.wheel("left");
  s.battery_percent(55.0);
  left.publish(s);
  f.period();
  f.period();
  EXPECT_GT(f.left(), 0.1);
  s.battery_percent(18.0);
  left.publish(s);
  f.period();
  EXPECT_EQ(f.left(), 0.0);
  EXPECT_NE(f.reason().find("battery low: 18.0 % (left wheel) below 20.0 %"), std::string::npos)
      << f.reason();
  EXPECT_TRUE(f.rig.log->contains("battery low"));
}

TEST(RowFsmGuards, OneLidarLostGoesOnAtReducedSpeedWithAWarningNamingIt) {
  Rig f("{lidar_loss: {timeout: 0.5, speed: 0.5}, diagnostics_period: 0.5}",
        with({{"front_lines", "/front/lines"}, {"back_lines", "/back/lines"}}));
  std::vector<diagnostic_msgs::msg::DiagnosticArray> diagnostics;
  f.rig.context("monitor").subscribe<diagnostic_msgs::msg::DiagnosticArray>(
      "/diagnostics", [&](const auto& m) { diagnostics.push_back(*m); });
  auto front =
      f.rig.context("findlines_front").publisher<engrais_msgs::msg::LineSet>("/front/lines");
  auto back = f.rig.context("findlines_back").publisher<engrais_msgs::msg::LineSet>("/back/lines");
  for (int i = 0; i < 8; ++i) {
    back.publish(engrais_msgs::msg::LineSet{});
    if (i < 2) front.publish(engrais_msgs::msg::LineSet{});
    f.period();
  }
  EXPECT_DOUBLE_EQ(f.left(), 0.1);
  EXPECT_TRUE(f.rig.log->contains("front lidar lost"));
  EXPECT_TRUE(f.rig.log->contains("continuing on the back lidar at 50 % speed"));
  EXPECT_NE(f.reason().find("front lidar lost"), std::string::npos) << f.reason();
  // The diagnostics say it too: navigation held to nothing, the lidars at WARN naming the front.
  ASSERT_FALSE(diagnostics.empty());
  bool lidars_warn = false, navigation = false;
  for (const auto& s : diagnostics.back().status()) {
    if (s.name() == "fsm: lidars")
      lidars_warn = s.level() == diagnostic_msgs::msg::DiagnosticStatus_Constants::WARN &&
                    s.message().find("front lidar lost") != std::string::npos;
    navigation = navigation || s.name() == "fsm: navigation";
    EXPECT_EQ(s.hardware_id(), "fsm");
  }
  EXPECT_TRUE(lidars_warn);
  EXPECT_TRUE(navigation);
}

TEST(RowFsmGuards, BadGuardParametersNameTheirKey) {
  for (const auto& [yaml, needle] : std::vector<std::pair<std::string, std::string>>{
           {"{battery_min_percent: 150}", "'battery_min_percent'"},
           {"{lidar_loss: {speed: 0}}", "'speed'"},
           {"{obstacle_stop: {enabled: true, confirm: 0}}", "'confirm'"},
           {"{use_mode: true, initial_mode: auto}", "'initial_mode'"}}) {
    testing::ComponentRig rig;
    std::string what;
    try {
      rig.make("engrais::RowFsm", "fsm", yaml, kRemaps);
    } catch (const std::exception& e) {
      what = e.what();
    }
    EXPECT_NE(what.find(needle), std::string::npos) << yaml << ": " << what;
  }
}

}  // namespace
}  // namespace engrais
