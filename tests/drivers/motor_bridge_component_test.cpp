// engrais::MotorBridge and engrais::Heartbeat end to end: the bridge opens the slave side of a
// pseudo-terminal as its serial port (the real termios code path, no device); a simulated Ez-Wheel
// answers on the master side.
#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>

#include <cmath>
#include <thread>

#include "engrais/msgs/engrais_msgs.hpp"
#include "support/component_rig.hpp"
#include "support/fake_ezwheel.hpp"

namespace engrais {
namespace {

using engrais_msgs::msg::Heartbeat;
using engrais_msgs::msg::WheelCommand;
using engrais_msgs::msg::WheelStatus;
using std::chrono::milliseconds;

struct Pty {
  Pty() {
    master = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0) {
      throw std::runtime_error("no pseudo-terminal available");
    }
    slave = ::ptsname(master);
  }
  ~Pty() { ::close(master); }
  // Moves bytes between the bridge and the simulated wheel.
  void serve(testing::FakeEzWheel& wheel) {
    std::uint8_t buf[512];
    ssize_t n;
    while ((n = ::read(master, buf, sizeof buf)) > 0) {
      const auto reply = wheel.handle(std::span(buf, static_cast<std::size_t>(n)));
      if (!reply.empty() && ::write(master, reply.data(), reply.size()) < 0) break;
    }
  }
  int master = -1;
  std::string slave;
};

TEST(MotorBridgeComponent, DrivesTheSimulatedWheelThroughASerialPort) {
  Pty pty;
  testing::FakeEzWheel wheel;
  testing::ComponentRig rig;
  auto& central = rig.context("central");
  auto commands = central.publisher<WheelCommand>("/wheels/command");
  std::vector<WheelStatus> statuses;
  central.subscribe<WheelStatus>(
      "/wheels/left/status",
      [&](const std::shared_ptr<const WheelStatus>& m) { statuses.push_back(*m); });
  auto heartbeat = rig.make("engrais::Heartbeat", "heartbeat", "{sender: central}",
                            {{"heartbeat", "/safety/heartbeat"}, {"teleop", "/teleop/command"}});
  auto teleop = central.publisher<engrais_msgs::msg::TeleopCommand>("/teleop/command");
  auto bridge = rig.make("engrais::MotorBridge", "motor_left",
                         "{wheel: left, forward_is_clockwise: false, device: " + pty.slave +
                             ", baud: 115200, max_speed: 0.7}",
                         {{"command", "/wheels/command"},
                          {"heartbeat", "/safety/heartbeat"},
                          {"status", "/wheels/left/status"}});
  heartbeat->start();
  bridge->start();
  auto run = [&](int ms) {
    for (int i = 0; i < ms / 5; ++i) {
      rig.run_for(milliseconds(5));
      std::this_thread::sleep_for(std::chrono::microseconds(300));  // let the pty deliver
      pty.serve(wheel);
    }
  };
  WheelCommand c;
  c.left(0.5);
  c.right(-0.5);
  commands.publish(c);
  run(300);
  EXPECT_EQ(wheel.last_velocity(), -18);  // left wheel: forward is counter-clockwise
  c.left(2.0);                            // clamped to 0.7 m/s = 2.52 km/h
  commands.publish(c);
  run(100);
  EXPECT_EQ(wheel.last_velocity(), -25);
  ASSERT_FALSE(statuses.empty());
  EXPECT_EQ(statuses.back().wheel(), "left");
  // The fake's wheel structure says clockwise: backward on the left side.
  EXPECT_NEAR(statuses.back().speed(), -32.2 / 3.6, 1e-9);
  EXPECT_DOUBLE_EQ(statuses.back().battery_percent(), 66.0);
  EXPECT_EQ(statuses.back().status_bits() & 0xFFFFFFu, 0x0A08C5u);

  // A teleop emergency is latched into the heartbeat and stops the wheel.
  engrais_msgs::msg::TeleopCommand e;
  e.emergency(true);
  teleop.publish(e);
  commands.publish(c);
  run(100);
  EXPECT_EQ(wheel.last_velocity(), 0);
  e.emergency(false);
  teleop.publish(e);
  commands.publish(c);
  run(100);
  EXPECT_EQ(wheel.last_velocity(), -25);

  // Heartbeat silent: stopped within 500 ms + one send period.
  heartbeat->stop();
  for (int i = 0; i < 9; ++i) {
    commands.publish(c);
    run(50);
  }
  EXPECT_EQ(wheel.last_velocity(), -25);  // 450 ms of silence: still allowed
  for (int i = 0; i < 3; ++i) {
    commands.publish(c);
    run(50);
  }
  EXPECT_EQ(wheel.last_velocity(), 0);
  EXPECT_TRUE(rig.log->contains("wheel stopped: heartbeat silent"));
  bridge->stop();
  pty.serve(wheel);
  EXPECT_EQ(wheel.last_velocity(), 0);
}

// A board boots before its USB serial adapter: start() does not fail, the missing port is named in
// a warning and reopened with a growing delay, and the wheel is driven once the port appears.
TEST(MotorBridgeComponent, MissingDeviceIsRetriedUntilItAppears) {
  Pty pty;
  testing::FakeEzWheel wheel;
  const std::filesystem::path device =
      std::filesystem::temp_directory_path() / ("engrais_ttyUSB_" + std::to_string(::getpid()));
  std::filesystem::remove(device);
  testing::ComponentRig rig;
  std::vector<WheelStatus> statuses;
  rig.context("central").subscribe<WheelStatus>(
      "/wheels/right/status",
      [&](const std::shared_ptr<const WheelStatus>& m) { statuses.push_back(*m); });
  auto bridge = rig.make("engrais::MotorBridge", "motor_right",
                         "{wheel: right, forward_is_clockwise: true, device: " + device.string() +
                             ", reopen_period: 0.05, reopen_max_period: 0.2}",
                         {{"status", "/wheels/right/status"}});
  ASSERT_NO_THROW(bridge->start());
  rig.run_for(milliseconds(700));
  EXPECT_TRUE(rig.log->contains("right wheel unavailable: cannot open the serial port: "));
  EXPECT_TRUE(rig.log->contains(device.string()));
  EXPECT_TRUE(rig.log->contains("retrying in 0.05 s, then backing off to every 0.2 s"));
  EXPECT_TRUE(statuses.empty());

  std::filesystem::create_symlink(pty.slave, device);  // the adapter is plugged in
  for (int i = 0; i < 400 && statuses.empty(); ++i) {
    rig.run_for(milliseconds(5));
    std::this_thread::sleep_for(std::chrono::microseconds(300));
    pty.serve(wheel);
  }
  bridge->stop();
  std::filesystem::remove(device);
  EXPECT_FALSE(statuses.empty());
  EXPECT_TRUE(rig.log->contains("right wheel on " + device.string() + " at 115200 baud after "));
}

TEST(MotorBridgeComponent, ParametersAreChecked) {
  testing::ComponentRig rig;
  EXPECT_THROW(rig.make("engrais::MotorBridge", "m", "{wheel: middle, forward_is_clockwise: true}"),
               std::exception);
  EXPECT_THROW(rig.make("engrais::MotorBridge", "m2", "{wheel: left}"), std::exception);
  EXPECT_THROW(rig.make("engrais::MotorBridge", "m3",
                        "{wheel: left, forward_is_clockwise: true, send_period: 0.2}"),
               std::exception);
}

TEST(HeartbeatComponent, PublishesEvery20msWithASequence) {
  testing::ComponentRig rig;
  std::vector<Heartbeat> beats;
  rig.context("probe").subscribe<Heartbeat>(
      "/safety/heartbeat", [&](const std::shared_ptr<const Heartbeat>& m) { beats.push_back(*m); });
  auto hb = rig.make("engrais::Heartbeat", "hb", "{sender: central}",
                     {{"heartbeat", "/safety/heartbeat"}});
  hb->start();
  rig.run_for(milliseconds(1000));
  ASSERT_EQ(beats.size(), 51u);  // one at start, then every 20 ms
  for (std::size_t i = 0; i < beats.size(); ++i) {
    EXPECT_EQ(beats[i].sequence_number(), i);
    EXPECT_EQ(beats[i].sender(), "central");
    EXPECT_FALSE(beats[i].emergency());
  }
}

}  // namespace
}  // namespace engrais
