// Device access for the teleop components, behind small interfaces so the mappers stay testable.
#pragma once

#include <termios.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engrais/teleop/teleop_mapper.hpp"

namespace engrais::teleop {

class JoystickSource {
 public:
  virtual ~JoystickSource() = default;
  // Events waiting now (never blocks); throws std::runtime_error when the device is gone.
  virtual std::vector<JoystickEvent> poll() = 0;
};

// /dev/input/jsN through the Linux joystick API (struct js_event), opened non-blocking.
class LinuxJoystick final : public JoystickSource {
 public:
  explicit LinuxJoystick(std::string device);  // throws naming the device
  ~LinuxJoystick() override;
  LinuxJoystick(const LinuxJoystick&) = delete;
  LinuxJoystick& operator=(const LinuxJoystick&) = delete;
  std::vector<JoystickEvent> poll() override;

 private:
  std::string device_;
  int fd_ = -1;
  std::vector<std::uint8_t> partial_;  // a js_event split across reads (pipes in tests)
};

// A terminal in raw, non-blocking input mode (no line buffering, no echo; Ctrl-C still signals).
// The previous settings come back in the destructor, in restore() and at process exit.
class RawTerminal {
 public:
  explicit RawTerminal(const std::string& device);  // "" = standard input; throws if not a tty
  ~RawTerminal();
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;
  std::size_t read_available(std::span<std::uint8_t> buffer);
  void restore();

 private:
  std::string name_;
  int fd_ = -1;
  bool owns_fd_ = false;
  int saved_flags_ = 0;
  termios saved_{};
  bool raw_ = false;
};

}  // namespace engrais::teleop
