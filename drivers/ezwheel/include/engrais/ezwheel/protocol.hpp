// Ez-Wheel serial protocol: request frames, response decoding, data decoding.
//
// How the protocol's frame tables read (written out here because their checksum formula is
// terse):
// * byte 1 "Frame Size" counts every byte after itself: a read request is 17 bytes on the wire
//   and carries 0x0F, a write request with 4 data bytes is 21 bytes and carries 0x13, a response
//   with n data bytes is 9 + n bytes and carries 0x07 + n. So total length = frame size + 2.
// * In the checksum formula, "size" is the total length. The CRC is the last byte, at index
//   size - 1, and the sum runs over bytes 2 .. size - 2 inclusive: every byte except the sync
//   byte, the size byte and the CRC itself ("the sum of every byte outside of the two first
//   ones"), modulo 256.
// * Data addresses are sent in the order the data table lists them (bytes 11..14).
// * The session ID cycles 0x10..0x1F and is echoed by every response, error or not.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace engrais::ezwheel {

using Bytes = std::vector<std::uint8_t>;

inline constexpr std::uint8_t kSync = 0xAA;
inline constexpr std::uint8_t kQuickSessionFrame = 0x08;  // requests
inline constexpr std::uint8_t kRunSessionFrame = 0x01;    // responses
inline constexpr std::uint8_t kRequestRead = 0x01;
inline constexpr std::uint8_t kRequestWrite = 0x02;
inline constexpr std::uint8_t kResponseRead = 0x41;
inline constexpr std::uint8_t kResponseWrite = 0x42;
inline constexpr std::uint8_t kResponseError = 0xFF;
inline constexpr std::uint8_t kFirstSession = 0x10;
inline constexpr std::uint8_t kLastSession = 0x1F;
inline constexpr std::size_t kReadRequestSize = 17;
inline constexpr std::size_t kResponseHeaderSize = 9;  // a response without data

// An entry of the protocol's data table: address and size in bytes.
struct DataItem {
  std::array<std::uint8_t, 4> address;
  std::uint8_t size;
};
inline constexpr DataItem kAbsoluteVelocity{{0x00, 0x00, 0x04, 0x08}, 2};
inline constexpr DataItem kBatteryLevel{{0x01, 0x00, 0x06, 0x06}, 1};
inline constexpr DataItem kSetVelocity{{0x00, 0x00, 0x04, 0x07}, 4};
inline constexpr DataItem kWheelStructure{{0x00, 0x00, 0x04, 0x06}, 4};

// Sum of frame[2 .. size-2] mod 256, for a complete frame including its CRC byte.
std::uint8_t checksum(std::span<const std::uint8_t> frame);

// 0x10, 0x11, ... 0x1F, 0x10, ...; advanced once per answered exchange.
class SessionCounter {
 public:
  std::uint8_t current() const { return id_; }
  void advance() { id_ = id_ == kLastSession ? kFirstSession : static_cast<std::uint8_t>(id_ + 1); }

 private:
  std::uint8_t id_ = kFirstSession;
};

Bytes make_read_request(std::uint8_t session, const DataItem& item);
Bytes make_write_request(std::uint8_t session, const DataItem& item,
                         std::span<const std::uint8_t> data);

enum class Rotation : std::uint8_t { kNone = 0, kClockwise = 1, kCounterClockwise = 2 };

// Velocity data of a write (the "Velocity Data Structure"): direction byte, unused torque-mode
// byte, 10-bit speed in 0.1 km/h, least significant byte first. Speeds above 1023 are clamped.
std::array<std::uint8_t, 4> encode_velocity(Rotation direction, std::uint16_t speed_decikmh);
// Signed rim speed (km/h, positive forward) to velocity data. Which rotation is "forward" depends
// on the side of the robot the wheel is mounted on (clockwise is seen from the wheel's back).
std::array<std::uint8_t, 4> encode_velocity_kmh(double kmh, bool forward_is_clockwise);
Bytes make_velocity_request(std::uint8_t session, double kmh, bool forward_is_clockwise);

// A frame as it arrived: complete, synchronised, CRC checked.
struct Frame {
  Bytes bytes;
  std::uint8_t frame_type() const { return bytes[2]; }
  std::uint8_t session() const { return bytes[3]; }
};

enum class ResponseKind { kReadData, kWriteAck, kError };

struct Response {
  ResponseKind kind;
  std::uint8_t session;
  Bytes data;  // the data bytes of a read response
};

// Interprets a frame as a wheel response; nullopt with `why` filled when it is not one.
std::optional<Response> decode_response(const Frame& frame, std::string* why = nullptr);

// Requests as the wheel sees them (used by the simulated wheel in tests and tools).
struct Request {
  std::uint8_t session;
  std::uint8_t type;  // kRequestRead or kRequestWrite
  std::array<std::uint8_t, 4> address;
  std::uint8_t data_size;
  Bytes data;  // write requests only
};
std::optional<Request> decode_request(const Frame& frame, std::string* why = nullptr);
Bytes make_read_response(std::uint8_t session, std::span<const std::uint8_t> data);
Bytes make_write_ack(std::uint8_t session);
Bytes make_error_response(std::uint8_t session);

// Streaming frame extractor: bytes in any chunking, frames out. Garbage before a sync byte, a bad
// size or a wrong CRC drops one byte and searches for the next sync, so the parser always
// resynchronises; every drop is counted and described.
class FrameParser {
 public:
  struct Error {
    std::string what;
    std::size_t skipped;  // bytes discarded
  };

  void feed(std::span<const std::uint8_t> bytes);
  // Next complete frame, or nullopt when more bytes are needed.
  std::optional<Frame> next();
  // Errors seen since the last call.
  std::vector<Error> take_errors();
  std::size_t buffered() const { return buffer_.size() - head_; }
  void reset();

 private:
  Bytes buffer_;
  std::size_t head_ = 0;
  std::vector<Error> errors_;
  std::size_t garbage_ = 0;  // bytes skipped while looking for a sync byte
};

// Data decoding.
double decode_absolute_velocity_kmh(std::span<const std::uint8_t> data);  // 2 bytes, 0.1 km/h
int decode_battery_percent(std::span<const std::uint8_t> data);           // 1 byte, 1 %

// Wheel structure (4 bytes, word = data4 << 24 | data3 << 16 | data2 << 8 | data1). Data 4
// (speed MSBs, error, charger, battery) was not reliable on the robot; `raw` keeps it.
struct WheelStructure {
  std::uint32_t raw = 0;
  Rotation direction = Rotation::kNone;
  bool speed_mode = false;
  bool engine_brake = false;
  int torque = 0;          // 10 bits, no unit
  int speed_decikmh = 0;   // 10 bits, 0.1 km/h
  bool ok = false;         // error bit: 1 = no error
  int charger_status = 0;  // 0 not plugged, 1 detected, 2 charging
  int battery_status = 0;  // 0 OK, 1 50 %, 2 30 %, 3 0 %
};
WheelStructure decode_wheel_structure(std::span<const std::uint8_t> data);

std::string to_hex(std::span<const std::uint8_t> bytes);

}  // namespace engrais::ezwheel
