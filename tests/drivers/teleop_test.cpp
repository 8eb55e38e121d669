// Teleop mappers, key decoding and the differential-drive mix, without devices.
#include <gtest/gtest.h>

#include <cmath>

#include "engrais/teleop/teleop_mapper.hpp"

namespace engrais::teleop {
namespace {

using std::chrono::milliseconds;
using T = JoystickEvent::Type;

JoystickEvent axis(int n, int v) {
  return {T::kAxis, n, v, false};
}
JoystickEvent button(int n, bool down, bool initial = false) {
  return {T::kButton, n, down, initial};
}

TEST(TeleopMapper, StickNeedsTheDeadman) {
  TeleopMapper m({});
  m.on_event(axis(1, -32767));  // stick fully up
  m.on_event(axis(0, 32767));   // and fully right
  EXPECT_EQ(m.state().linear, 0.0);
  m.on_event(button(4, true));  // L1 held
  const auto s = m.state();
  EXPECT_TRUE(s.deadman);
  EXPECT_DOUBLE_EQ(s.linear, 0.5);
  EXPECT_DOUBLE_EQ(s.angular, -1.0);  // right turn is clockwise
  m.on_event(button(4, false));
  EXPECT_EQ(m.state().linear, 0.0);
}

TEST(TeleopMapper, DeadzoneAndDpadOverride) {
  JoystickMapping map;
  map.deadzone = 0.2;
  TeleopMapper m(map);
  m.on_event(button(4, true));
  m.on_event(axis(1, -6000));  // inside the dead zone
  EXPECT_EQ(m.state().linear, 0.0);
  m.on_event(axis(1, -32767 * 6 / 10));
  EXPECT_NEAR(m.state().linear, 0.5 * (0.6 - 0.2) / 0.8, 1e-4);
  m.on_event(axis(7, 32767));   // D-pad down overrides the stick
  m.on_event(axis(6, -32767));  // and left
  EXPECT_DOUBLE_EQ(m.state().linear, -0.25);
  EXPECT_DOUBLE_EQ(m.state().angular, 0.5);
}

TEST(TeleopMapper, ModeToggleOnPressOnlyAndNotOnStartupState) {
  TeleopMapper m({});
  m.on_event(button(9, true, /*initial=*/true));
  EXPECT_EQ(m.state().mode, Mode::kManual);
  EXPECT_FALSE(m.take_mode_changed());
  m.on_event(button(9, false));
  m.on_event(button(9, true));
  EXPECT_EQ(m.state().mode, Mode::kAutomatic);
  EXPECT_TRUE(m.take_mode_changed());
  EXPECT_FALSE(m.take_mode_changed());
  m.on_event(button(9, true));  // auto-repeat of a held button: no second toggle
  EXPECT_EQ(m.state().mode, Mode::kAutomatic);
}

TEST(TeleopMapper, EmergencyLatchesUntilReleased) {
  TeleopMapper m({});
  m.on_event(button(4, true));
  m.on_event(axis(1, -32767));
  m.on_event(button(1, true));
  m.on_event(button(1, false));
  EXPECT_TRUE(m.state().emergency);
  EXPECT_EQ(m.state().linear, 0.0);
  m.on_disconnect();
  EXPECT_TRUE(m.state().emergency);  // losing the controller does not release it
  m.on_event(button(8, true));
  EXPECT_FALSE(m.state().emergency);
  EXPECT_FALSE(m.state().deadman);
}

TEST(KeyDecoder, ArrowsSplitAcrossReads) {
  KeyDecoder d;
  const std::uint8_t a[] = {0x1B, '['};
  const std::uint8_t b[] = {'A', 0x1B, '[', 'D', ' ', 'e', 'q'};
  EXPECT_TRUE(d.feed(a).empty());
  EXPECT_EQ(d.feed(b),
            (std::vector<Key>{Key::kUp, Key::kLeft, Key::kSpace, Key::kEmergency, Key::kOther}));
}

TEST(KeyboardMapper, MotionLastsWhileKeysRepeat) {
  KeyboardMapper k({});
  k.on_key(milliseconds(0), Key::kUp);
  EXPECT_DOUBLE_EQ(k.state(milliseconds(100)).linear, 0.3);
  EXPECT_TRUE(k.state(milliseconds(600)).deadman);
  EXPECT_EQ(k.state(milliseconds(601)).linear, 0.0);
  k.on_key(milliseconds(700), Key::kRight);
  EXPECT_DOUBLE_EQ(k.state(milliseconds(700)).angular, -0.6);
  EXPECT_EQ(k.state(milliseconds(700)).linear, 0.0);
  k.on_key(milliseconds(710), Key::kStop);
  EXPECT_FALSE(k.state(milliseconds(710)).deadman);
  k.on_key(milliseconds(720), Key::kSpace);
  EXPECT_EQ(k.state(milliseconds(720)).mode, Mode::kAutomatic);
  EXPECT_TRUE(k.take_mode_changed());
  k.on_key(milliseconds(730), Key::kEmergency);
  k.on_key(milliseconds(740), Key::kUp);
  EXPECT_TRUE(k.state(milliseconds(740)).emergency);
  EXPECT_EQ(k.state(milliseconds(740)).linear, 0.0);
  k.on_key(milliseconds(750), Key::kRelease);
  EXPECT_FALSE(k.state(milliseconds(750)).emergency);
}

TEST(Mix, DifferentialDriveWithTrackAndSaturation) {
  auto w = mix(0.5, 0.0, 0.55, 0.7);
  EXPECT_DOUBLE_EQ(w.left, 0.5);
  EXPECT_DOUBLE_EQ(w.right, 0.5);
  w = mix(0.0, 1.0, 0.55, 0.7);  // spin left in place
  EXPECT_DOUBLE_EQ(w.left, -0.275);
  EXPECT_DOUBLE_EQ(w.right, 0.275);
  w = mix(0.6, 1.0, 0.55, 0.7);  // 0.325 / 0.875: scaled so the right wheel is at 0.7
  EXPECT_DOUBLE_EQ(w.right, 0.7);
  EXPECT_NEAR(w.left, 0.325 * 0.7 / 0.875, 1e-12);
  w = mix(std::nan(""), 0.0, 0.55, 0.7);
  EXPECT_EQ(w.left, 0.0);
}

}  // namespace
}  // namespace engrais::teleop
