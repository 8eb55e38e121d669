// The narrow byte interface the wheel driver talks through: a serial port on the robot, memory in
// tests. Neither call blocks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace engrais::ezwheel {

class ByteChannel {
 public:
  virtual ~ByteChannel() = default;
  // Queues every byte for sending; throws std::runtime_error naming the device on failure.
  virtual void write(std::span<const std::uint8_t> bytes) = 0;
  // Copies up to buffer.size() received bytes; returns 0 when nothing is waiting.
  virtual std::size_t read_available(std::span<std::uint8_t> buffer) = 0;
};

// POSIX termios serial port: raw 8N1, no flow control, non-blocking. Opening throws a
// std::runtime_error naming the device and the system's reason.
class PosixSerial final : public ByteChannel {
 public:
  PosixSerial(std::string device, int baud);
  ~PosixSerial() override;
  PosixSerial(const PosixSerial&) = delete;
  PosixSerial& operator=(const PosixSerial&) = delete;

  void write(std::span<const std::uint8_t> bytes) override;
  std::size_t read_available(std::span<std::uint8_t> buffer) override;
  const std::string& device() const { return device_; }

 private:
  std::string device_;
  int fd_ = -1;
};

// True when `baud` is a rate PosixSerial can set.
bool is_supported_baud(int baud);

// Two in-memory queues: what the driver wrote (`sent`) and what it will read (`incoming`).
class MemoryChannel final : public ByteChannel {
 public:
  void write(std::span<const std::uint8_t> bytes) override {
    sent.insert(sent.end(), bytes.begin(), bytes.end());
  }
  std::size_t read_available(std::span<std::uint8_t> buffer) override {
    std::size_t n = 0;
    while (n < buffer.size() && !incoming.empty()) {
      buffer[n++] = incoming.front();
      incoming.pop_front();
    }
    return n;
  }
  std::vector<std::uint8_t> sent;
  std::deque<std::uint8_t> incoming;
};

}  // namespace engrais::ezwheel
