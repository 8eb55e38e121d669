// Teleop components end to end: the PS4 component reads js_event records from a FIFO standing in
// for /dev/input/js0, the keyboard component a pseudo-terminal; the mixer picks the wheel command.
#include <fcntl.h>
#include <linux/joystick.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>

#include "engrais/msgs/engrais_msgs.hpp"
#include "support/component_rig.hpp"

namespace engrais {
namespace {

using engrais_msgs::msg::DriveMode;
using engrais_msgs::msg::Heartbeat;
using engrais_msgs::msg::TeleopCommand;
using engrais_msgs::msg::WheelCommand;
using std::chrono::milliseconds;

struct Received {
  std::vector<TeleopCommand> commands;
  std::vector<DriveMode> modes;
  std::vector<Heartbeat> beats;
  std::vector<WheelCommand> wheels;
  void attach(composition::Context& c) {
    c.subscribe<TeleopCommand>("/teleop/command",
                               [this](const auto& m) { commands.push_back(*m); });
    c.subscribe<DriveMode>("/teleop/mode", [this](const auto& m) { modes.push_back(*m); });
    c.subscribe<Heartbeat>("/safety/heartbeat", [this](const auto& m) { beats.push_back(*m); });
    c.subscribe<WheelCommand>("/wheels/command", [this](const auto& m) { wheels.push_back(*m); });
  }
};

const std::map<std::string, std::string> kTeleopRemaps{
    {"command", "/teleop/command"}, {"mode", "/teleop/mode"}, {"heartbeat", "/safety/heartbeat"}};

TEST(Ps4TeleopComponent, ReadsJoystickEventsAndDrivesTheMixer) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("engrais_js_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto fifo = (dir / "js0").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);

  testing::ComponentRig rig;
  Received got;
  got.attach(rig.context("probe"));
  auto ps4 =
      rig.make("engrais::Ps4Teleop", "ps4", "{device: " + fifo + ", sender: pc}", kTeleopRemaps);
  auto mixer = rig.make("engrais::TeleopMixer", "mixer", "{track: 0.55, max_wheel_speed: 0.7}",
                        {{"teleop", "/teleop/command"},
                         {"mode", "/teleop/mode"},
                         {"auto_command", "/nav/wheel_command"},
                         {"command", "/wheels/command"}});
  auto nav = rig.context("nav").publisher<WheelCommand>("/nav/wheel_command");
  ps4->start();
  const int w = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
  ASSERT_GE(w, 0);
  auto send = [&](std::uint8_t type, std::uint8_t number, std::int16_t value) {
    js_event e{0, value, type, number};
    ASSERT_EQ(::write(w, &e, sizeof e), static_cast<ssize_t>(sizeof e));
  };
  send(JS_EVENT_BUTTON | JS_EVENT_INIT, 9, 0);
  send(JS_EVENT_BUTTON, 4, 1);     // deadman
  send(JS_EVENT_AXIS, 1, -32767);  // full forward
  rig.run_for(milliseconds(200));
  ASSERT_FALSE(got.commands.empty());
  EXPECT_DOUBLE_EQ(got.commands.back().linear(), 0.5);
  EXPECT_TRUE(got.commands.back().deadman());
  ASSERT_FALSE(got.wheels.empty());
  EXPECT_DOUBLE_EQ(got.wheels.back().left(), 0.5);
  EXPECT_DOUBLE_EQ(got.wheels.back().right(), 0.5);
  EXPECT_GE(got.beats.size(), 9u);  // every 20 ms
  EXPECT_EQ(got.beats.back().sender(), "pc");
  EXPECT_FALSE(got.beats.back().emergency());
  ASSERT_FALSE(got.modes.empty());
  EXPECT_EQ(got.modes.back().mode(), 0);

  // Options: automatic; the navigation's command now passes through the mixer.
  send(JS_EVENT_BUTTON, 9, 1);
  rig.run_for(milliseconds(100));
  EXPECT_EQ(got.modes.back().mode(), 1);
  WheelCommand auto_cmd;
  auto_cmd.left(0.2);
  auto_cmd.right(0.3);
  nav.publish(auto_cmd);
  rig.run_for(milliseconds(10));
  EXPECT_DOUBLE_EQ(got.wheels.back().left(), 0.2);
  EXPECT_DOUBLE_EQ(got.wheels.back().right(), 0.3);

  // Circle: emergency latched into the heartbeat; the mixer sends zeros.
  send(JS_EVENT_BUTTON, 1, 1);
  rig.run_for(milliseconds(100));
  EXPECT_TRUE(got.beats.back().emergency());
  EXPECT_TRUE(got.commands.back().emergency());
  nav.publish(auto_cmd);
  rig.run_for(milliseconds(10));
  EXPECT_EQ(got.wheels.back().left(), 0.0);
  EXPECT_TRUE(rig.log->contains("EMERGENCY latched"));

  ps4->stop();
  ::close(w);
  std::filesystem::remove_all(dir);
}

TEST(Ps4TeleopComponent, MissingDeviceIsAClearError) {
  testing::ComponentRig rig;
  auto ps4 = rig.make("engrais::Ps4Teleop", "ps4", "{device: /nonexistent/js9}", kTeleopRemaps);
  try {
    ps4->start();
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'/nonexistent/js9'"), std::string::npos) << e.what();
  }
}

TEST(KeyboardTeleopComponent, ReadsKeysFromATerminalAndRestoresIt) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const std::string slave = ::ptsname(master);
  const int probe = ::open(slave.c_str(), O_RDWR | O_NOCTTY);
  termios before{};
  ::tcgetattr(probe, &before);
  ASSERT_TRUE(before.c_lflag & ICANON);

  testing::ComponentRig rig;
  Received got;
  got.attach(rig.context("probe"));
  auto kb = rig.make("engrais::KeyboardTeleop", "keyboard", "{tty: " + slave + "}", kTeleopRemaps);
  kb->start();
  termios during{};
  ::tcgetattr(probe, &during);
  EXPECT_FALSE(during.c_lflag & ICANON);
  EXPECT_FALSE(during.c_lflag & ECHO);

  const char up[] = "\x1b[A";
  ASSERT_EQ(::write(master, up, 3), 3);
  usleep(20000);  // the pty delivers asynchronously
  rig.run_for(milliseconds(100));
  ASSERT_FALSE(got.commands.empty());
  EXPECT_DOUBLE_EQ(got.commands.back().linear(), 0.3);
  ASSERT_EQ(::write(master, " e", 2), 2);
  usleep(20000);
  rig.run_for(milliseconds(100));
  EXPECT_EQ(got.modes.back().mode(), 1);
  EXPECT_TRUE(got.commands.back().emergency());
  EXPECT_TRUE(got.beats.back().emergency());

  kb->stop();
  termios after{};
  ::tcgetattr(probe, &after);
  EXPECT_TRUE(after.c_lflag & ICANON);
  EXPECT_TRUE(after.c_lflag & ECHO);
  ::close(probe);
  ::close(master);
}

TEST(KeyboardTeleopComponent, RefusesANonTerminal) {
  testing::ComponentRig rig;
  auto kb = rig.make("engrais::KeyboardTeleop", "keyboard", "{tty: /dev/null}", kTeleopRemaps);
  try {
    kb->start();
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not a terminal"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace engrais
