// A non-blocking TCP client socket for the scanner: connect (with a timeout, or in steps for
// reconnection from a timer), send, and read whatever has arrived.
#pragma once

#include <chrono>
#include <cstdint>
#include <span>
#include <string>

namespace engrais::sick_tim {

class TcpClient {
 public:
  enum class State { kClosed, kConnecting, kConnected };

  TcpClient(std::string host, std::uint16_t port) : host_(std::move(host)), port_(port) {}
  ~TcpClient() { close(); }
  TcpClient(const TcpClient&) = delete;
  TcpClient& operator=(const TcpClient&) = delete;

  // Starts a connection without waiting; throws std::runtime_error when the host is unknown.
  void begin_connect();
  // Advances a pending connection; returns true once connected. Throws on refusal or error.
  bool finish_connect(std::chrono::milliseconds wait);
  // begin_connect + finish_connect, throwing "host:port: ..." if not connected within `timeout`.
  void connect(std::chrono::milliseconds timeout);

  void send(std::span<const std::uint8_t> bytes);
  // Bytes received so far (up to buffer.size()); 0 when none. Throws when the peer closed.
  std::size_t receive(std::span<std::uint8_t> buffer);
  void close();
  State state() const { return state_; }
  std::string endpoint() const { return host_ + ":" + std::to_string(port_); }

 private:
  std::string host_;
  std::uint16_t port_;
  int fd_ = -1;
  State state_ = State::kClosed;
};

}  // namespace engrais::sick_tim
