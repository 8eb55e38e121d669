#include "engrais/sick_tim/tcp_client.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace engrais::sick_tim {

namespace {
std::string reason(int err) {
  return std::strerror(err);
}
}  // namespace

void TcpClient::begin_connect() {
  close();
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const std::string port = std::to_string(port_);
  if (const int rc = ::getaddrinfo(host_.c_str(), port.c_str(), &hints, &found); rc != 0) {
    throw std::runtime_error(endpoint() + ": cannot resolve host: " + ::gai_strerror(rc));
  }
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    ::freeaddrinfo(found);
    throw std::runtime_error(endpoint() + ": socket: " + reason(errno));
  }
  const int one = 1;
  ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  const int rc = ::connect(fd_, found->ai_addr, found->ai_addrlen);
  const int err = errno;
  ::freeaddrinfo(found);
  if (rc == 0) {
    state_ = State::kConnected;
  } else if (err == EINPROGRESS) {
    state_ = State::kConnecting;
  } else {
    close();
    throw std::runtime_error(endpoint() + ": connect: " + reason(err));
  }
}

bool TcpClient::finish_connect(std::chrono::milliseconds wait) {
  if (state_ == State::kConnected) return true;
  if (state_ != State::kConnecting) throw std::runtime_error(endpoint() + ": not connecting");
  pollfd p{fd_, POLLOUT, 0};
  const int rc = ::poll(&p, 1, static_cast<int>(wait.count()));
  if (rc < 0 && errno != EINTR) throw std::runtime_error(endpoint() + ": poll: " + reason(errno));
  if (rc <= 0) return false;
  int err = 0;
  socklen_t len = sizeof err;
  ::getsockopt(fd_, SOL_SOCKET, SO_ERROR, &err, &len);
  if (err != 0) {
    close();
    throw std::runtime_error(endpoint() + ": connect: " + reason(err));
  }
  state_ = State::kConnected;
  return true;
}

void TcpClient::connect(std::chrono::milliseconds timeout) {
  begin_connect();
  if (!finish_connect(timeout)) {
    close();
    throw std::runtime_error(endpoint() + ": connect: no answer within " +
                             std::to_string(timeout.count()) + " ms");
  }
}

void TcpClient::send(std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && (errno == EINTR || errno == EAGAIN)) {
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 10);  // commands are a few bytes; a full buffer means a stalled scanner
    } else {
      const int err = errno;
      close();
      throw std::runtime_error(endpoint() + ": send: " + reason(err));
    }
  }
}

std::size_t TcpClient::receive(std::span<std::uint8_t> buffer) {
  if (state_ != State::kConnected) return 0;
  for (;;) {
    const ssize_t n = ::recv(fd_, buffer.data(), buffer.size(), 0);
    if (n > 0) return static_cast<std::size_t>(n);
    if (n == 0) {
      close();
      throw std::runtime_error(endpoint() + ": connection closed by the scanner");
    }
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return 0;
    const int err = errno;
    close();
    throw std::runtime_error(endpoint() + ": recv: " + reason(err));
  }
}

void TcpClient::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  state_ = State::kClosed;
}

}  // namespace engrais::sick_tim
