// SICK CoLa B (binary SOPAS) framing and the LMDscandata telegram.
//
// Frame: 02 02 02 02 | payload length, 4 bytes big-endian | payload | XOR of the payload bytes.
// Payload: "<command> <name> " in ASCII followed by binary big-endian fields.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace engrais::sick_tim {

using Bytes = std::vector<std::uint8_t>;

class TelegramError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::uint8_t xor_checksum(std::span<const std::uint8_t> payload);
Bytes encode_frame(std::span<const std::uint8_t> payload);
// A command as text ("sMN Run") with optional binary arguments appended after a space.
Bytes encode_command(std::string_view command, std::span<const std::uint8_t> arguments = {});

// The commands that start streaming, as the sick_scan start-up log sends them: log in as
// authorised client, start measuring, run, and subscribe to scan data events.
std::vector<Bytes> start_commands();

// The longest payload a TiM sends: its largest telegram, an LMDscandata of 811 beams with distance
// and RSSI channels, is 3,365 bytes; twice that leaves room for the optional blocks. A corrupted
// length byte then holds the parser for at most 8 kB, about two scans, instead of a megabyte.
inline constexpr std::size_t kMaxTimPayload = 8192;

// Streaming frame extractor. Bad checksums, impossible lengths and bytes outside frames are
// reported and skipped; the parser resynchronises on the next 02 02 02 02.
class FrameParser {
 public:
  explicit FrameParser(std::size_t max_payload = kMaxTimPayload) : max_payload_(max_payload) {}
  void feed(std::span<const std::uint8_t> bytes);
  std::optional<Bytes> next();  // the payload of the next valid frame
  std::vector<std::string> take_errors() { return std::exchange(errors_, {}); }
  std::size_t buffered() const { return buffer_.size() - head_; }

 private:
  Bytes buffer_;
  std::size_t head_ = 0;
  std::size_t max_payload_;
  std::size_t garbage_ = 0;
  std::vector<std::string> errors_;
};

// "sSN LMDscandata" -> {"sSN", "LMDscandata"}.
struct CommandName {
  std::string type;
  std::string name;
};
CommandName command_of(std::span<const std::uint8_t> payload);

struct Channel16 {
  std::string content;  // "DIST1", "RSSI1", ...
  float scale = 1.0f;
  float offset = 0.0f;
  std::int32_t start_angle = 0;    // 1/10000 degree, device frame
  std::uint16_t angular_step = 0;  // 1/10000 degree
  std::vector<std::uint16_t> data;
};

struct ScanTelegram {
  std::uint16_t version = 0;
  std::uint16_t device_number = 0;
  std::uint32_t serial_number = 0;
  std::uint16_t telegram_counter = 0;
  std::uint16_t scan_counter = 0;
  std::uint32_t time_since_startup_us = 0;
  std::uint32_t time_of_transmission_us = 0;
  std::uint32_t scan_frequency = 0;         // 1/100 Hz
  std::uint32_t measurement_frequency = 0;  // 100 Hz
  std::vector<Channel16> channels16;
  const Channel16* find(std::string_view content) const;
};

// Parses the payload of an "sSN LMDscandata" (event) or "sRA LMDscandata" (poll reply). Throws
// TelegramError naming the field and byte offset when the telegram is not a scan or is cut short.
ScanTelegram parse_scan(std::span<const std::uint8_t> payload);

// A scan in the ROS convention: angles in radians, counter-clockwise, 0 straight ahead.
struct Scan {
  float angle_min = 0;
  float angle_max = 0;
  float angle_increment = 0;
  float time_increment = 0;
  float scan_time = 0;
  std::vector<float> ranges;       // metres; +inf for no echo or below range_min
  std::vector<float> intensities;  // RSSI1 when the scanner sends it
};

struct ScanConversion {
  // The TiM's 0 degree points along its right side: ROS angle = device angle + offset.
  double angle_offset_deg = -90.0;
  double range_min = 0.05;  // metres; shorter values are error codes (0 = no echo)
  double range_max = 25.0;
};
Scan to_scan(const ScanTelegram& telegram, const ScanConversion& conversion = {});

}  // namespace engrais::sick_tim
