#include "engrais/teleop/teleop_mapper.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace engrais::teleop {

namespace {
void require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string(field) + " " + what);
}
}  // namespace

void JoystickMapping::validate() const {
  for (int i : {axis_linear, axis_angular, axis_dpad_x, axis_dpad_y, button_deadman, button_mode,
                button_emergency, button_release}) {
    require(i >= 0 && i < 64, "axis/button index", "must be in 0..63");
  }
  require(max_linear > 0 && std::isfinite(max_linear), "max_linear", "must be positive");
  require(max_angular > 0 && std::isfinite(max_angular), "max_angular", "must be positive");
  require(deadzone >= 0 && deadzone < 1, "deadzone", "must be in [0, 1)");
  require(dpad_fraction > 0 && dpad_fraction <= 1, "dpad_fraction", "must be in (0, 1]");
}

TeleopMapper::TeleopMapper(JoystickMapping mapping, Mode initial)
    : m_(mapping), axes_(64, 0), buttons_(64, 0), mode_(initial) {
  m_.validate();
}

void TeleopMapper::on_event(const JoystickEvent& e) {
  if (e.number < 0 || e.number >= 64) return;
  if (e.type == JoystickEvent::Type::kAxis) {
    axes_[static_cast<std::size_t>(e.number)] = std::clamp(e.value, -32767, 32767);
    return;
  }
  const bool pressed = e.value != 0;
  const bool was = buttons_[static_cast<std::size_t>(e.number)] != 0;
  buttons_[static_cast<std::size_t>(e.number)] = pressed ? 1 : 0;
  if (e.initial || !pressed || was) return;  // act on real presses only, not the start-up state
  if (e.number == m_.button_emergency) emergency_ = true;
  if (e.number == m_.button_release && !button(m_.button_emergency)) emergency_ = false;
  if (e.number == m_.button_mode) {
    mode_ = mode_ == Mode::kManual ? Mode::kAutomatic : Mode::kManual;
    mode_changed_ = true;
  }
}

void TeleopMapper::on_disconnect() {
  std::fill(axes_.begin(), axes_.end(), 0);
  std::fill(buttons_.begin(), buttons_.end(), 0);
}

double TeleopMapper::axis(int number) const {
  const double v = axes_[static_cast<std::size_t>(number)] / 32767.0;
  if (std::abs(v) <= m_.deadzone) return 0.0;
  return std::copysign((std::abs(v) - m_.deadzone) / (1.0 - m_.deadzone), v);
}

bool TeleopMapper::button(int number) const {
  return buttons_[static_cast<std::size_t>(number)] != 0;
}

TeleopState TeleopMapper::state() const {
  TeleopState s;
  s.mode = mode_;
  s.emergency = emergency_;
  s.deadman = button(m_.button_deadman);
  // Joystick axes grow downwards and rightwards; forward and left turns are positive here.
  double forward = -axis(m_.axis_linear);
  double left = -axis(m_.axis_angular);
  const int dx = axes_[static_cast<std::size_t>(m_.axis_dpad_x)];
  const int dy = axes_[static_cast<std::size_t>(m_.axis_dpad_y)];
  if (dx != 0 || dy != 0) {
    forward = dy < 0 ? m_.dpad_fraction : dy > 0 ? -m_.dpad_fraction : 0.0;
    left = dx < 0 ? m_.dpad_fraction : dx > 0 ? -m_.dpad_fraction : 0.0;
  }
  if (s.deadman && !s.emergency) {
    s.linear = forward * m_.max_linear;
    s.angular = left * m_.max_angular;
  }
  return s;
}

std::vector<Key> KeyDecoder::feed(std::span<const std::uint8_t> bytes) {
  std::vector<Key> keys;
  for (std::uint8_t b : bytes) {
    if (escape_ == 1) {
      escape_ = b == '[' ? 2 : 0;
      if (escape_ == 0) keys.push_back(Key::kOther);
      continue;
    }
    if (escape_ == 2) {
      escape_ = 0;
      switch (b) {
        case 'A':
          keys.push_back(Key::kUp);
          break;
        case 'B':
          keys.push_back(Key::kDown);
          break;
        case 'C':
          keys.push_back(Key::kRight);
          break;
        case 'D':
          keys.push_back(Key::kLeft);
          break;
        default:
          keys.push_back(Key::kOther);
          break;
      }
      continue;
    }
    switch (b) {
      case 0x1B:
        escape_ = 1;
        break;
      case ' ':
        keys.push_back(Key::kSpace);
        break;
      case 'e':
      case 'E':
        keys.push_back(Key::kEmergency);
        break;
      case 'r':
      case 'R':
        keys.push_back(Key::kRelease);
        break;
      case 'x':
      case 'X':
      case 's':
      case 'S':
        keys.push_back(Key::kStop);
        break;
      default:
        keys.push_back(Key::kOther);
        break;
    }
  }
  return keys;
}

void KeyboardMapping::validate() const {
  require(linear > 0 && std::isfinite(linear), "linear_speed", "must be positive");
  require(angular > 0 && std::isfinite(angular), "angular_speed", "must be positive");
  require(hold.count() > 0, "hold", "must be positive");
}

KeyboardMapper::KeyboardMapper(KeyboardMapping mapping, Mode initial)
    : m_(mapping), mode_(initial) {
  m_.validate();
}

void KeyboardMapper::on_key(Time now, Key key) {
  const auto motion = [&](double linear, double angular) {
    linear_ = linear;
    angular_ = angular;
    last_motion_ = now;
  };
  switch (key) {
    case Key::kUp:
      motion(m_.linear, 0.0);
      break;
    case Key::kDown:
      motion(-m_.linear, 0.0);
      break;
    case Key::kLeft:
      motion(0.0, m_.angular);
      break;
    case Key::kRight:
      motion(0.0, -m_.angular);
      break;
    case Key::kStop:
      last_motion_.reset();
      break;
    case Key::kEmergency:
      emergency_ = true;
      last_motion_.reset();
      break;
    case Key::kRelease:
      emergency_ = false;
      break;
    case Key::kSpace:
      mode_ = mode_ == Mode::kManual ? Mode::kAutomatic : Mode::kManual;
      mode_changed_ = true;
      break;
    case Key::kOther:
      break;
  }
}

TeleopState KeyboardMapper::state(Time now) const {
  TeleopState s;
  s.mode = mode_;
  s.emergency = emergency_;
  s.deadman = last_motion_ && now - *last_motion_ <= m_.hold && !emergency_;
  if (s.deadman) {
    s.linear = linear_;
    s.angular = angular_;
  }
  return s;
}

WheelSpeeds mix(double linear, double angular, double track, double max_wheel_speed) {
  if (!std::isfinite(linear) || !std::isfinite(angular)) return {};
  WheelSpeeds w{linear - angular * track / 2.0, linear + angular * track / 2.0};
  const double peak = std::max(std::abs(w.left), std::abs(w.right));
  if (peak > max_wheel_speed && peak > 0.0) {
    const double k = max_wheel_speed / peak;
    w.left *= k;
    w.right *= k;
  }
  return w;
}

}  // namespace engrais::teleop
