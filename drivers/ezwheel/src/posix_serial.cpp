#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "engrais/ezwheel/byte_channel.hpp"

namespace engrais::ezwheel {

namespace {

speed_t to_speed(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    default:
      return B0;
  }
}

std::runtime_error os_error(const std::string& device, const std::string& what) {
  return std::runtime_error("serial port '" + device + "': " + what + ": " + std::strerror(errno));
}

}  // namespace

bool is_supported_baud(int baud) {
  return to_speed(baud) != B0;
}

PosixSerial::PosixSerial(std::string device, int baud) : device_(std::move(device)) {
  if (!is_supported_baud(baud)) {
    throw std::runtime_error("serial port '" + device_ + "': unsupported baud rate " +
                             std::to_string(baud));
  }
  fd_ = ::open(device_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw os_error(device_, "cannot open");
  termios tio{};
  if (::tcgetattr(fd_, &tio) != 0) {
    const auto e = os_error(device_, "not a serial port (tcgetattr)");
    ::close(fd_);
    throw e;
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS | PARENB);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  ::cfsetispeed(&tio, to_speed(baud));
  ::cfsetospeed(&tio, to_speed(baud));
  if (::tcsetattr(fd_, TCSANOW, &tio) != 0) {
    const auto e = os_error(device_, "cannot configure (tcsetattr)");
    ::close(fd_);
    throw e;
  }
  ::tcflush(fd_, TCIOFLUSH);  // stale bytes from before we opened would desynchronise sessions
}

PosixSerial::~PosixSerial() {
  if (fd_ >= 0) ::close(fd_);
}

void PosixSerial::write(std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  int spins = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else if (n < 0 && errno == EAGAIN && ++spins < 1000) {
      continue;  // frames are ~20 bytes; a full kernel buffer drains within microseconds
    } else {
      throw os_error(device_, "write failed");
    }
  }
}

std::size_t PosixSerial::read_available(std::span<std::uint8_t> buffer) {
  for (;;) {
    const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
    if (n >= 0) return static_cast<std::size_t>(n);
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return 0;
    throw os_error(device_, "read failed");
  }
}

}  // namespace engrais::ezwheel
