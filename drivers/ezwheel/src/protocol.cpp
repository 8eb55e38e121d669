#include "engrais/ezwheel/protocol.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace engrais::ezwheel {

namespace {

// Frame sizes a wheel or a host ever sends: a bare response (9 bytes) up to a write request with
// 8 data bytes (25). Anything else after a sync byte is garbage, not a frame.
constexpr std::size_t kMinFrame = kResponseHeaderSize;
constexpr std::size_t kMaxFrame = kReadRequestSize + 8;

Bytes make_request(std::uint8_t session, std::uint8_t type, std::uint8_t frame_id,
                   const DataItem& item, std::span<const std::uint8_t> data) {
  if (session < kFirstSession || session > kLastSession) {
    throw std::invalid_argument("ezwheel: session ID " + to_hex(std::span(&session, 1)) +
                                " outside 0x10..0x1F");
  }
  Bytes f;
  f.reserve(kReadRequestSize + data.size());
  const auto n = static_cast<std::uint8_t>(data.size());
  f.push_back(kSync);
  f.push_back(static_cast<std::uint8_t>(kReadRequestSize - 2 + n));
  f.push_back(kQuickSessionFrame);
  f.push_back(session);
  f.push_back(frame_id);
  f.push_back(static_cast<std::uint8_t>(0x0A + n));
  f.insert(f.end(), {0x00, 0x00, 0x00});
  f.push_back(type);
  f.push_back(0x05);
  f.insert(f.end(), item.address.begin(), item.address.end());
  f.push_back(item.size);
  f.insert(f.end(), data.begin(), data.end());
  f.push_back(0x00);
  f.back() = checksum(f);
  return f;
}

Bytes make_response(std::uint8_t session, std::uint8_t kind, std::span<const std::uint8_t> data) {
  const auto n = static_cast<std::uint8_t>(data.size());
  Bytes f(kResponseHeaderSize + n, 0x00);
  f[0] = kSync;
  f[1] = static_cast<std::uint8_t>(0x07 + n);
  f[2] = kRunSessionFrame;
  f[3] = session;
  f[5] = static_cast<std::uint8_t>(0x02 + n);
  f[6] = kind;
  f[7] = n;
  std::copy(data.begin(), data.end(), f.begin() + 8);
  f.back() = checksum(f);
  return f;
}

void set(std::string* why, std::string text) {
  if (why) *why = std::move(text);
}

}  // namespace

std::string to_hex(std::span<const std::uint8_t> bytes) {
  std::string out;
  char buf[6];
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::snprintf(buf, sizeof buf, i ? " %02X" : "%02X", bytes[i]);
    out += buf;
  }
  return out;
}

std::uint8_t checksum(std::span<const std::uint8_t> frame) {
  unsigned sum = 0;
  for (std::size_t i = 2; i + 1 < frame.size(); ++i) sum += frame[i];
  return static_cast<std::uint8_t>(sum & 0xFFu);
}

Bytes make_read_request(std::uint8_t session, const DataItem& item) {
  return make_request(session, kRequestRead, 0x01, item, {});
}

Bytes make_write_request(std::uint8_t session, const DataItem& item,
                         std::span<const std::uint8_t> data) {
  if (data.size() != item.size) {
    throw std::invalid_argument("ezwheel: write of " + std::to_string(data.size()) +
                                " bytes to an item of " + std::to_string(item.size));
  }
  return make_request(session, kRequestWrite, 0x00, item, data);
}

std::array<std::uint8_t, 4> encode_velocity(Rotation direction, std::uint16_t speed_decikmh) {
  const std::uint16_t s = std::min<std::uint16_t>(speed_decikmh, 1023);
  return {static_cast<std::uint8_t>(direction == Rotation::kCounterClockwise ? 0x16 : 0x15), 0x00,
          static_cast<std::uint8_t>(s & 0xFF), static_cast<std::uint8_t>(s >> 8)};
}

std::array<std::uint8_t, 4> encode_velocity_kmh(double kmh, bool forward_is_clockwise) {
  if (!std::isfinite(kmh)) kmh = 0.0;  // never send a NaN-derived speed to a motor
  const double units = std::min(std::round(std::abs(kmh) * 10.0), 1023.0);
  const bool clockwise = (kmh >= 0.0) == forward_is_clockwise;
  return encode_velocity(clockwise ? Rotation::kClockwise : Rotation::kCounterClockwise,
                         static_cast<std::uint16_t>(units));
}

Bytes make_velocity_request(std::uint8_t session, double kmh, bool forward_is_clockwise) {
  const auto data = encode_velocity_kmh(kmh, forward_is_clockwise);
  return make_write_request(session, kSetVelocity, data);
}

std::optional<Response> decode_response(const Frame& frame, std::string* why) {
  const auto& b = frame.bytes;
  if (b.size() < kMinFrame) {
    set(why, "response of " + std::to_string(b.size()) + " bytes, shorter than 9");
    return std::nullopt;
  }
  if (b[2] != kRunSessionFrame) {
    set(why, "frame type " + to_hex(std::span(&b[2], 1)) + " is not a response (0x01)");
    return std::nullopt;
  }
  const std::size_t n = b[7];
  Response r{ResponseKind::kError, b[3], {}};
  switch (b[6]) {
    case kResponseError:
      r.kind = ResponseKind::kError;
      return r;
    case kResponseWrite:
      r.kind = ResponseKind::kWriteAck;
      return r;
    case kResponseRead:
      if (b.size() != kResponseHeaderSize + n) {
        set(why, "read response announces " + std::to_string(n) + " data bytes in a frame of " +
                     std::to_string(b.size()));
        return std::nullopt;
      }
      r.kind = ResponseKind::kReadData;
      r.data.assign(b.begin() + 8, b.begin() + 8 + static_cast<std::ptrdiff_t>(n));
      return r;
    default:
      set(why, "unknown response type " + to_hex(std::span(&b[6], 1)));
      return std::nullopt;
  }
}

std::optional<Request> decode_request(const Frame& frame, std::string* why) {
  const auto& b = frame.bytes;
  if (b.size() < kReadRequestSize || b[2] != kQuickSessionFrame) {
    set(why, "not a request frame: " + to_hex(b));
    return std::nullopt;
  }
  if (b[3] < kFirstSession || b[3] > kLastSession) {  // make_request refuses to send those
    set(why, "request with session " + to_hex(std::span(&b[3], 1)) + " outside 0x10..0x1F");
    return std::nullopt;
  }
  Request r;
  r.session = b[3];
  r.type = b[9];
  std::copy(b.begin() + 11, b.begin() + 15, r.address.begin());
  r.data_size = b[15];
  if (r.type == kRequestWrite) {
    if (b.size() != kReadRequestSize + r.data_size) {
      set(why, "write request size does not match its data size: " + to_hex(b));
      return std::nullopt;
    }
    r.data.assign(b.begin() + 16, b.end() - 1);
  } else if (r.type != kRequestRead || b.size() != kReadRequestSize) {
    set(why, "unknown request: " + to_hex(b));
    return std::nullopt;
  }
  return r;
}

Bytes make_read_response(std::uint8_t session, std::span<const std::uint8_t> data) {
  return make_response(session, kResponseRead, data);
}
Bytes make_write_ack(std::uint8_t session) {
  return make_response(session, kResponseWrite, {});
}
Bytes make_error_response(std::uint8_t session) {
  return make_response(session, kResponseError, {});
}

void FrameParser::feed(std::span<const std::uint8_t> bytes) {
  if (head_ > 4096) {  // compact now and then instead of erasing per frame
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(head_));
    head_ = 0;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
}

std::optional<Frame> FrameParser::next() {
  while (buffered() > 0) {
    const std::uint8_t* p = buffer_.data() + head_;
    const std::size_t avail = buffered();
    if (p[0] != kSync) {
      ++head_;
      ++garbage_;
      continue;
    }
    if (garbage_ > 0) {
      errors_.push_back({std::to_string(garbage_) + " bytes before a sync byte", garbage_});
      garbage_ = 0;
    }
    if (avail < 3) return std::nullopt;
    const std::size_t total = std::size_t{p[1]} + 2;
    const bool type_ok = p[2] == kRunSessionFrame || p[2] == kQuickSessionFrame;
    if (total < kMinFrame || total > kMaxFrame || !type_ok) {
      errors_.push_back({"sync byte followed by an impossible header " + to_hex({p, 3}), 1});
      ++head_;
      continue;
    }
    if (avail < total) return std::nullopt;  // truncated so far: wait for the rest
    const std::span<const std::uint8_t> frame(p, total);
    const std::uint8_t expected = checksum(frame);
    if (frame[total - 1] != expected) {
      errors_.push_back({"CRC mismatch (got " + to_hex(frame.subspan(total - 1)) + ", expected " +
                             to_hex(std::span(&expected, 1)) + ") in " + to_hex(frame),
                         1});
      ++head_;  // the sync byte may have been data: resynchronise one byte later
      continue;
    }
    Frame out{Bytes(frame.begin(), frame.end())};
    head_ += total;
    return out;
  }
  return std::nullopt;
}

std::vector<FrameParser::Error> FrameParser::take_errors() {
  if (garbage_ > 0 && buffered() == 0) {
    errors_.push_back({std::to_string(garbage_) + " bytes without a sync byte", garbage_});
    garbage_ = 0;
  }
  return std::exchange(errors_, {});
}

void FrameParser::reset() {
  buffer_.clear();
  head_ = 0;
  garbage_ = 0;
}

double decode_absolute_velocity_kmh(std::span<const std::uint8_t> data) {
  if (data.size() != 2) {
    throw std::invalid_argument("ezwheel: absolute velocity needs 2 data bytes, got " +
                                std::to_string(data.size()));
  }
  return static_cast<double>(data[0] | (data[1] << 8)) / 10.0;
}

int decode_battery_percent(std::span<const std::uint8_t> data) {
  if (data.size() != 1) {
    throw std::invalid_argument("ezwheel: battery level needs 1 data byte, got " +
                                std::to_string(data.size()));
  }
  return data[0];
}

WheelStructure decode_wheel_structure(std::span<const std::uint8_t> data) {
  if (data.size() != 4) {
    throw std::invalid_argument("ezwheel: wheel structure needs 4 data bytes, got " +
                                std::to_string(data.size()));
  }
  WheelStructure w;
  w.raw = std::uint32_t{data[0]} | std::uint32_t{data[1]} << 8 | std::uint32_t{data[2]} << 16 |
          std::uint32_t{data[3]} << 24;
  const auto bits = [&](int first, int count) {
    return static_cast<int>((w.raw >> first) & ((1u << count) - 1u));
  };
  const int dir = bits(0, 2);
  w.direction = dir == 1   ? Rotation::kClockwise
                : dir == 2 ? Rotation::kCounterClockwise
                           : Rotation::kNone;
  w.speed_mode = bits(2, 1) != 0;
  w.engine_brake = bits(4, 1) != 0;
  w.torque = bits(6, 10);
  w.speed_decikmh = bits(16, 10);
  w.ok = bits(26, 1) != 0;
  w.charger_status = bits(27, 2);
  w.battery_status = bits(29, 2);
  return w;
}

}  // namespace engrais::ezwheel
