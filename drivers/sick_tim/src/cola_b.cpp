#include "engrais/sick_tim/cola_b.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <utility>

namespace engrais::sick_tim {

namespace {

constexpr std::uint8_t kStx = 0x02;

// Big-endian reader that names the field it failed on.
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> b) : b_(b) {}
  void need(std::size_t n, const char* field) const {
    if (pos_ + n > b_.size()) {
      throw TelegramError("LMDscandata cut short reading " + std::string(field) + " at byte " +
                          std::to_string(pos_) + " of " + std::to_string(b_.size()));
    }
  }
  std::uint8_t u8(const char* f) {
    need(1, f);
    return b_[pos_++];
  }
  std::uint16_t u16(const char* f) {
    need(2, f);
    const auto v = static_cast<std::uint16_t>(b_[pos_] << 8 | b_[pos_ + 1]);
    pos_ += 2;
    return v;
  }
  std::uint32_t u32(const char* f) {
    need(4, f);
    const std::uint32_t v = std::uint32_t{b_[pos_]} << 24 | std::uint32_t{b_[pos_ + 1]} << 16 |
                            std::uint32_t{b_[pos_ + 2]} << 8 | std::uint32_t{b_[pos_ + 3]};
    pos_ += 4;
    return v;
  }
  float f32(const char* f) { return std::bit_cast<float>(u32(f)); }
  std::string text(std::size_t n, const char* f) {
    need(n, f);
    std::string s(reinterpret_cast<const char*>(b_.data() + pos_), n);
    pos_ += n;
    return s;
  }
  void skip(std::size_t n, const char* f) {
    need(n, f);
    pos_ += n;
  }
  std::size_t pos() const { return pos_; }

 private:
  std::span<const std::uint8_t> b_;
  std::size_t pos_ = 0;
};

}  // namespace

std::uint8_t xor_checksum(std::span<const std::uint8_t> payload) {
  std::uint8_t x = 0;
  for (auto b : payload) x ^= b;
  return x;
}

Bytes encode_frame(std::span<const std::uint8_t> payload) {
  Bytes f{kStx, kStx, kStx, kStx};
  const auto n = static_cast<std::uint32_t>(payload.size());
  for (int shift = 24; shift >= 0; shift -= 8) f.push_back(static_cast<std::uint8_t>(n >> shift));
  f.insert(f.end(), payload.begin(), payload.end());
  f.push_back(xor_checksum(payload));
  return f;
}

Bytes encode_command(std::string_view command, std::span<const std::uint8_t> arguments) {
  Bytes payload(command.begin(), command.end());
  if (!arguments.empty()) {
    payload.push_back(' ');
    payload.insert(payload.end(), arguments.begin(), arguments.end());
  }
  return encode_frame(payload);
}

std::vector<Bytes> start_commands() {
  const std::uint8_t access[] = {0x03, 0xF4, 0x72, 0x47, 0x44};  // level 3, "client" password
  const std::uint8_t on[] = {0x01};
  return {encode_command("sMN SetAccessMode", access), encode_command("sMN LMCstartmeas"),
          encode_command("sMN Run"), encode_command("sEN LMDscandata", on)};
}

void FrameParser::feed(std::span<const std::uint8_t> bytes) {
  if (head_ > (1u << 16)) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(head_));
    head_ = 0;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
}

std::optional<Bytes> FrameParser::next() {
  while (buffered() > 0) {
    const std::uint8_t* p = buffer_.data() + head_;
    const std::size_t avail = buffered();
    const std::size_t stx = std::min<std::size_t>(avail, 4);
    if (!std::all_of(p, p + stx, [](std::uint8_t b) { return b == kStx; })) {
      ++head_;
      ++garbage_;
      continue;
    }
    if (avail < 8) return std::nullopt;
    if (garbage_ > 0) {
      errors_.push_back("skipped " + std::to_string(garbage_) + " bytes outside a CoLa B frame");
      garbage_ = 0;
    }
    const std::size_t length = std::size_t{p[4]} << 24 | std::size_t{p[5]} << 16 |
                               std::size_t{p[6]} << 8 | std::size_t{p[7]};
    if (length == 0 || length > max_payload_) {
      errors_.push_back("CoLa B frame with impossible length " + std::to_string(length));
      ++head_;
      continue;
    }
    if (avail < 8 + length + 1) return std::nullopt;
    const std::span<const std::uint8_t> payload(p + 8, length);
    const std::uint8_t want = xor_checksum(payload);
    if (p[8 + length] != want) {
      errors_.push_back("CoLa B checksum mismatch on a frame of " + std::to_string(length) +
                        " bytes (got " + std::to_string(p[8 + length]) + ", expected " +
                        std::to_string(want) + "); frame skipped");
      ++head_;  // resynchronise: the next 02 02 02 02 may start inside this one
      continue;
    }
    Bytes out(payload.begin(), payload.end());
    head_ += 8 + length + 1;
    return out;
  }
  return std::nullopt;
}

CommandName command_of(std::span<const std::uint8_t> payload) {
  CommandName c;
  std::size_t i = 0;
  for (; i < payload.size() && payload[i] != ' ' && i < 3; ++i) c.type += char(payload[i]);
  if (i < payload.size() && payload[i] == ' ') ++i;
  for (; i < payload.size() && payload[i] != ' ' && c.name.size() < 64; ++i) {
    c.name += static_cast<char>(payload[i]);
  }
  return c;
}

const Channel16* ScanTelegram::find(std::string_view content) const {
  for (const auto& c : channels16) {
    if (c.content == content) return &c;
  }
  return nullptr;
}

ScanTelegram parse_scan(std::span<const std::uint8_t> payload) {
  const CommandName cmd = command_of(payload);
  if ((cmd.type != "sSN" && cmd.type != "sRA") || cmd.name != "LMDscandata") {
    const std::size_t n = std::min<std::size_t>(payload.size(), 24);
    std::string head;
    for (std::size_t i = 0; i < n; ++i) {
      head += payload[i] >= 0x20 && payload[i] < 0x7F ? char(payload[i]) : '.';
    }
    throw TelegramError("not a scan telegram: '" + head + "'");
  }
  Reader r(payload);
  r.skip(cmd.type.size() + 1 + cmd.name.size() + 1, "command");
  ScanTelegram t;
  t.version = r.u16("version");
  t.device_number = r.u16("device number");
  t.serial_number = r.u32("serial number");
  r.skip(2, "device status");
  t.telegram_counter = r.u16("telegram counter");
  t.scan_counter = r.u16("scan counter");
  t.time_since_startup_us = r.u32("time since start-up");
  t.time_of_transmission_us = r.u32("time of transmission");
  r.skip(2, "digital inputs");
  r.skip(2, "digital outputs");
  r.skip(2, "reserved");
  t.scan_frequency = r.u32("scan frequency");
  t.measurement_frequency = r.u32("measurement frequency");
  const std::uint16_t encoders = r.u16("number of encoders");
  r.skip(std::size_t{encoders} * 6, "encoder blocks");
  const std::uint16_t channels = r.u16("number of 16-bit channels");
  for (std::uint16_t c = 0; c < channels; ++c) {
    Channel16 ch;
    ch.content = r.text(5, "channel content");
    ch.scale = r.f32("scale factor");
    ch.offset = r.f32("scale offset");
    ch.start_angle = static_cast<std::int32_t>(r.u32("start angle"));
    ch.angular_step = r.u16("angular step");
    const std::uint16_t n = r.u16("number of data");
    r.need(std::size_t{n} * 2, ("data of channel " + ch.content).c_str());
    ch.data.resize(n);
    for (auto& v : ch.data) v = r.u16("data");
    if (!std::isfinite(ch.scale) || !std::isfinite(ch.offset)) {
      throw TelegramError("channel " + ch.content + " has a non-finite scale or offset");
    }
    t.channels16.push_back(std::move(ch));
  }
  // The 8-bit channels, position, name, comment, time and event blocks that may follow carry
  // nothing the LaserScan needs; they are not parsed.
  if (!t.find("DIST1")) throw TelegramError("scan telegram without a DIST1 channel");
  return t;
}

Scan to_scan(const ScanTelegram& t, const ScanConversion& c) {
  const Channel16& dist = *t.find("DIST1");
  if (dist.data.empty()) throw TelegramError("DIST1 channel has no data");
  if (dist.angular_step == 0) throw TelegramError("DIST1 channel has a zero angular step");
  constexpr double kDeg = std::numbers::pi / 180.0;
  Scan s;
  const double start = dist.start_angle / 10000.0 + c.angle_offset_deg;
  const double step = dist.angular_step / 10000.0;
  s.angle_min = static_cast<float>(start * kDeg);
  s.angle_increment = static_cast<float>(step * kDeg);
  s.angle_max =
      static_cast<float>((start + step * static_cast<double>(dist.data.size() - 1)) * kDeg);
  if (t.scan_frequency > 0) s.scan_time = static_cast<float>(100.0 / t.scan_frequency);
  if (t.measurement_frequency > 0) {
    s.time_increment = static_cast<float>(1.0 / (t.measurement_frequency * 100.0));
  }
  s.ranges.resize(dist.data.size());
  const float inf = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < dist.data.size(); ++i) {
    const double mm = dist.data[i] * double{dist.scale} + double{dist.offset};
    const double m = mm / 1000.0;
    s.ranges[i] = dist.data[i] == 0 || m < c.range_min ? inf : static_cast<float>(m);
  }
  if (const Channel16* rssi = t.find("RSSI1"); rssi && rssi->data.size() == dist.data.size()) {
    s.intensities.assign(rssi->data.begin(), rssi->data.end());
  }
  return s;
}

}  // namespace engrais::sick_tim
