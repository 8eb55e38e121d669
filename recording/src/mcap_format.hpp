// The MCAP container's record layout (major version 0): opcodes, magic and the little-endian
// primitives its records are made of. No C++ MCAP library is packaged in Debian, so the writer and
// reader of this folder implement the published record layout themselves; the tests read their
// files with the reference TypeScript library (@mcap/core) to keep them honest.
#pragma once

#include <zlib.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <string_view>

namespace engrais::recording::mcap {

inline constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// opcode (1) + content length (8)
inline constexpr std::size_t kRecordPrefix = 9;
// Footer content: summary_start, summary_offset_start, summary_crc.
inline constexpr std::size_t kFooterContent = 8 + 8 + 4;

inline std::uint32_t crc32_update(std::uint32_t crc, const void* data, std::size_t size) {
  return static_cast<std::uint32_t>(
      ::crc32_z(crc, static_cast<const Bytef*>(data), static_cast<z_size_t>(size)));
}

// Appends record fields to a byte buffer.
class Builder {
 public:
  std::string& bytes() { return out_; }
  void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u16(std::uint16_t v) { put(v); }
  void u32(std::uint32_t v) { put(v); }
  void u64(std::uint64_t v) { put(v); }
  void str(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    out_.append(s);
  }
  void raw(std::string_view s) { out_.append(s); }
  void string_map(const std::map<std::string, std::string>& m) {
    Builder inner;
    for (const auto& [k, v] : m) {
      inner.str(k);
      inner.str(v);
    }
    str(inner.out_);
  }
  // opcode, length, content: one whole record.
  void record(std::uint8_t opcode, std::string_view content) {
    u8(opcode);
    u64(content.size());
    raw(content);
  }

 private:
  template <class T>
  void put(T v) {
    char b[sizeof(T)];
    for (std::size_t i = 0; i < sizeof(T); ++i) b[i] = static_cast<char>((v >> (8 * i)) & 0xFF);
    out_.append(b, sizeof(T));
  }
  std::string out_;
};

// Reads record fields from a byte range; running past its end throws via `fail`, which the
// reader turns into an error naming the file and offset.
class Cursor {
 public:
  Cursor(std::string_view bytes, std::uint64_t base_offset) : bytes_(bytes), base_(base_offset) {}
  bool done() const { return pos_ >= bytes_.size(); }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  std::uint64_t offset() const { return base_ + pos_; }
  std::uint8_t u8() { return static_cast<std::uint8_t>(take(1)[0]); }
  std::uint16_t u16() { return get<std::uint16_t>(); }
  std::uint32_t u32() { return get<std::uint32_t>(); }
  std::uint64_t u64() { return get<std::uint64_t>(); }
  std::string_view str() { return take(u32()); }
  std::string_view take(std::uint64_t n) {
    if (n > remaining()) throw Truncated{offset(), n};
    std::string_view s = bytes_.substr(pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return s;
  }
  std::string_view rest() { return take(remaining()); }
  std::map<std::string, std::string> string_map() {
    Cursor inner(str(), offset());
    std::map<std::string, std::string> m;
    while (!inner.done()) {
      std::string key(inner.str());
      m[key] = std::string(inner.str());
    }
    return m;
  }

  struct Truncated {
    std::uint64_t offset;
    std::uint64_t wanted;
  };

 private:
  template <class T>
  T get() {
    std::string_view b = take(sizeof(T));
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i)
      v |= static_cast<T>(static_cast<T>(static_cast<std::uint8_t>(b[i])) << (8 * i));
    return v;
  }
  std::string_view bytes_;
  std::uint64_t base_;
  std::size_t pos_ = 0;
};

}  // namespace engrais::recording::mcap
