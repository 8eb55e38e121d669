// Teleoperation logic without devices: joystick events or key presses in, set points out.
//
// PS4 controller mapping (Linux joystick API, hid-playstation numbering; every index is a
// parameter because older hid-sony kernels number the buttons differently):
//   left stick      axis 1 (up = forward) -> linear, axis 0 (right = turn right) -> angular
//   D-pad           axes 7 / 6, the same directions at `dpad_fraction` of full speed; it
//                   overrides the stick while pressed
//   L1  (button 4)  deadman: nothing moves unless it is held
//   Options (9)     toggle manual / automatic
//   Circle (1)      emergency: latched until Share (8) is pressed
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

namespace engrais::teleop {

using Time = std::chrono::nanoseconds;

enum class Mode : std::uint8_t { kManual = 0, kAutomatic = 1 };

struct TeleopState {
  double linear = 0.0;   // m/s
  double angular = 0.0;  // rad/s, counter-clockwise positive
  bool deadman = false;
  bool emergency = false;
  Mode mode = Mode::kManual;
};

struct JoystickEvent {
  enum class Type { kButton, kAxis };
  Type type;
  int number;
  int value;     // axis -32767..32767, button 0/1
  bool initial;  // the driver's synthetic start-up state (JS_EVENT_INIT)
};

struct JoystickMapping {
  int axis_linear = 1;
  int axis_angular = 0;
  int axis_dpad_x = 6;
  int axis_dpad_y = 7;
  int button_deadman = 4;
  int button_mode = 9;
  int button_emergency = 1;
  int button_release = 8;
  double max_linear = 0.5;   // m/s at full stick
  double max_angular = 1.0;  // rad/s at full stick
  double deadzone = 0.1;     // fraction of the stick's travel
  double dpad_fraction = 0.5;
  void validate() const;  // throws std::invalid_argument naming the field
};

class TeleopMapper {
 public:
  explicit TeleopMapper(JoystickMapping mapping, Mode initial = Mode::kManual);
  void on_event(const JoystickEvent& e);
  // The device vanished: nothing is held any more (a latched emergency stays).
  void on_disconnect();
  TeleopState state() const;
  // True once per mode change, for publishing the new mode at once.
  bool take_mode_changed() { return std::exchange(mode_changed_, false); }

 private:
  double axis(int number) const;
  bool button(int number) const;
  JoystickMapping m_;
  std::vector<int> axes_;
  std::vector<int> buttons_;
  bool emergency_ = false;
  Mode mode_;
  bool mode_changed_ = false;
};

// Keys the keyboard teleop understands.
enum class Key { kUp, kDown, kLeft, kRight, kSpace, kEmergency, kRelease, kStop, kOther };

// Turns terminal bytes into keys; arrow keys arrive as ESC [ A..D, possibly split across reads.
class KeyDecoder {
 public:
  std::vector<Key> feed(std::span<const std::uint8_t> bytes);

 private:
  int escape_ = 0;  // 0 none, 1 after ESC, 2 after ESC [
};

struct KeyboardMapping {
  double linear = 0.3;   // m/s while an up/down arrow is held
  double angular = 0.6;  // rad/s while a left/right arrow is held
  // Terminals send no key release: motion stops when the key repeat stops for this long (longer
  // than a typical 500 ms repeat delay).
  std::chrono::milliseconds hold{600};
  void validate() const;
};

// Arrows move (one motion at a time, as long as they repeat), space toggles the mode, 'e' latches
// an emergency, 'r' releases it, 'x' or 's' stops at once.
class KeyboardMapper {
 public:
  explicit KeyboardMapper(KeyboardMapping mapping, Mode initial = Mode::kManual);
  void on_key(Time now, Key key);
  TeleopState state(Time now) const;
  bool take_mode_changed() { return std::exchange(mode_changed_, false); }

 private:
  KeyboardMapping m_;
  double linear_ = 0.0;
  double angular_ = 0.0;
  std::optional<Time> last_motion_;
  bool emergency_ = false;
  Mode mode_;
  bool mode_changed_ = false;
};

// Differential drive: body set point to rim speeds, scaled down together so that neither wheel
// exceeds max_wheel_speed (the turn radius is kept).
struct WheelSpeeds {
  double left = 0.0;
  double right = 0.0;
};
WheelSpeeds mix(double linear, double angular, double track, double max_wheel_speed);

}  // namespace engrais::teleop
