#include "engrais/teleop/devices.hpp"

#include <fcntl.h>
#include <linux/joystick.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>

namespace engrais::teleop {

namespace {

std::string os_error(const std::string& device, const char* what) {
  return "'" + device + "': " + what + ": " + std::strerror(errno);
}

// Terminals left in raw mode make the user's shell unusable; whatever the exit path, put every
// terminal this process changed back as it was.
struct SavedTerminal {
  int fd;
  termios settings;
};
std::mutex g_mutex;
std::vector<SavedTerminal> g_saved;

void restore_all_at_exit() {
  std::lock_guard lock(g_mutex);
  for (const auto& s : g_saved) ::tcsetattr(s.fd, TCSANOW, &s.settings);
}

}  // namespace

LinuxJoystick::LinuxJoystick(std::string device) : device_(std::move(device)) {
  fd_ = ::open(device_.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error("joystick " + os_error(device_, "cannot open"));
}

LinuxJoystick::~LinuxJoystick() {
  if (fd_ >= 0) ::close(fd_);
}

std::vector<JoystickEvent> LinuxJoystick::poll() {
  std::vector<JoystickEvent> events;
  std::uint8_t buf[sizeof(js_event) * 32];
  for (;;) {
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
    if (n < 0) throw std::runtime_error("joystick " + os_error(device_, "read failed"));
    if (n == 0) break;  // a FIFO without a writer; a real device never returns 0
    partial_.insert(partial_.end(), buf, buf + n);
  }
  std::size_t at = 0;
  for (; at + sizeof(js_event) <= partial_.size(); at += sizeof(js_event)) {
    js_event e;
    std::memcpy(&e, partial_.data() + at, sizeof e);
    const bool initial = (e.type & JS_EVENT_INIT) != 0;
    const int type = e.type & ~JS_EVENT_INIT;
    if (type == JS_EVENT_BUTTON) {
      events.push_back({JoystickEvent::Type::kButton, e.number, e.value, initial});
    } else if (type == JS_EVENT_AXIS) {
      events.push_back({JoystickEvent::Type::kAxis, e.number, e.value, initial});
    }
  }
  partial_.erase(partial_.begin(), partial_.begin() + static_cast<std::ptrdiff_t>(at));
  return events;
}

RawTerminal::RawTerminal(const std::string& device) : name_(device.empty() ? "stdin" : device) {
  if (device.empty()) {
    fd_ = STDIN_FILENO;
  } else {
    fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (fd_ < 0) throw std::runtime_error("keyboard " + os_error(device, "cannot open"));
    owns_fd_ = true;
  }
  if (!::isatty(fd_) || ::tcgetattr(fd_, &saved_) != 0) {
    if (owns_fd_) ::close(fd_);
    throw std::runtime_error("keyboard '" + name_ +
                             "' is not a terminal (run the keyboard teleop in a terminal)");
  }
  termios raw = saved_;
  raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
  raw.c_cc[VMIN] = 0;
  raw.c_cc[VTIME] = 0;
  saved_flags_ = ::fcntl(fd_, F_GETFL);
  {
    static std::once_flag registered;
    std::call_once(registered, [] { std::atexit(restore_all_at_exit); });
    std::lock_guard lock(g_mutex);
    g_saved.push_back({fd_, saved_});
  }
  ::tcsetattr(fd_, TCSANOW, &raw);
  ::fcntl(fd_, F_SETFL, saved_flags_ | O_NONBLOCK);
  raw_ = true;
}

RawTerminal::~RawTerminal() {
  restore();
  if (owns_fd_) ::close(fd_);
}

void RawTerminal::restore() {
  if (!raw_) return;
  ::tcsetattr(fd_, TCSANOW, &saved_);
  ::fcntl(fd_, F_SETFL, saved_flags_);
  raw_ = false;
  std::lock_guard lock(g_mutex);
  std::erase_if(g_saved, [&](const SavedTerminal& s) { return s.fd == fd_; });
}

std::size_t RawTerminal::read_available(std::span<std::uint8_t> buffer) {
  for (;;) {
    const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
    if (n >= 0) return static_cast<std::size_t>(n);
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return 0;
    throw std::runtime_error("keyboard " + os_error(name_, "read failed"));
  }
}

}  // namespace engrais::teleop
