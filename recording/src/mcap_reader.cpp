#include "engrais/recording/mcap_reader.hpp"

#include <algorithm>
#include <cstring>
#include <sstream>

#include "engrais/recording/mcap_error.hpp"
#include "mcap_format.hpp"

namespace engrais::recording {

namespace {

std::string opcode_name(std::uint8_t op) {
  std::ostringstream s;
  s << "0x" << std::hex << static_cast<int>(op);
  return s.str();
}

// Reads [offset, offset + n) of the file; the caller has checked the range.
std::string read_range(std::ifstream& in, std::uint64_t offset, std::uint64_t n) {
  std::string bytes(static_cast<std::size_t>(n), '\0');
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(bytes.data(), static_cast<std::streamsize>(n));
  return bytes;
}

}  // namespace

void McapReader::fail(std::uint64_t offset, const std::string& what) const {
  throw McapError(path_.string() + ": byte " + std::to_string(offset) + ": " + what);
}

McapReader::McapReader(const std::filesystem::path& path) : path_(path) {
  std::error_code ec;
  size_ = std::filesystem::file_size(path, ec);
  if (ec) throw McapError(path.string() + ": cannot read the recording: " + ec.message());
  std::ifstream in(path, std::ios::binary);
  if (!in) throw McapError(path.string() + ": cannot open the recording");
  const std::uint64_t minimum =
      2 * mcap::kMagic.size() + mcap::kRecordPrefix + mcap::kFooterContent;
  const std::string magic(reinterpret_cast<const char*>(mcap::kMagic.data()), mcap::kMagic.size());
  if (size_ < mcap::kMagic.size() || read_range(in, 0, magic.size()) != magic)
    fail(0, "not an MCAP file (no MCAP magic at the start)");
  if (size_ < minimum || read_range(in, size_ - magic.size(), magic.size()) != magic)
    fail(size_,
         "the file ends without the closing MCAP magic: the recording is truncated (was "
         "the recorder killed before it closed the file?)");
  const std::uint64_t footer_offset =
      size_ - magic.size() - mcap::kRecordPrefix - mcap::kFooterContent;
  const std::string footer_bytes =
      read_range(in, footer_offset, mcap::kRecordPrefix + mcap::kFooterContent);
  mcap::Cursor footer(footer_bytes, footer_offset);
  if (footer.u8() != mcap::kFooter || footer.u64() != mcap::kFooterContent)
    fail(footer_offset, "no footer record before the closing magic");
  const std::uint64_t summary_start = footer.u64();
  const std::uint64_t summary_offset_start = footer.u64();
  const std::uint32_t summary_crc = footer.u32();
  if (summary_start > footer_offset || summary_offset_start > footer_offset)
    fail(footer_offset,
         "footer points past itself (summary at byte " + std::to_string(summary_start) + ")");
  if (summary_start != 0 && summary_crc != 0) {
    const std::string summary = read_range(in, summary_start, footer_offset - summary_start);
    std::uint32_t crc = mcap::crc32_update(0, summary.data(), summary.size());
    crc = mcap::crc32_update(crc, footer_bytes.data(), mcap::kRecordPrefix + 16);
    if (crc != summary_crc) fail(summary_start, "summary section CRC mismatch (damaged file)");
  }
  scan(nullptr);
  if (summary_start != 0) read_summary(summary_start, footer_offset);
}

void McapReader::read_summary(std::uint64_t summary_start, std::uint64_t footer_offset) {
  std::ifstream in(path_, std::ios::binary);
  const std::string bytes = read_range(in, summary_start, footer_offset - summary_start);
  mcap::Cursor c(bytes, summary_start);
  try {
    while (!c.done()) {
      const std::uint64_t at = c.offset();
      const std::uint8_t op = c.u8();
      mcap::Cursor r(c.take(c.u64()), at + mcap::kRecordPrefix);
      if (op == mcap::kStatistics) {
        McapStatistics s;
        s.message_count = r.u64();
        r.u16();
        r.u32();
        r.u32();
        r.u32();
        s.chunk_count = r.u32();
        s.message_start_time = r.u64();
        s.message_end_time = r.u64();
        mcap::Cursor counts(r.str(), r.offset());
        while (!counts.done()) {
          const std::uint16_t channel = counts.u16();
          s.channel_message_counts[channel] = counts.u64();
        }
        if (s.message_count != message_count_)
          fail(at, "statistics count " + std::to_string(s.message_count) +
                       " messages, the data section holds " + std::to_string(message_count_));
        statistics_ = std::move(s);
      }
    }
  } catch (const mcap::Cursor::Truncated& t) {
    fail(t.offset, "summary record cut short (wanted " + std::to_string(t.wanted) + " bytes)");
  }
}

void McapReader::scan(const std::function<void(const McapMessageView&)>* visit) {
  std::ifstream in(path_, std::ios::binary);
  std::uint64_t at = mcap::kMagic.size();
  std::uint32_t data_crc = mcap::crc32_update(0, mcap::kMagic.data(), mcap::kMagic.size());
  bool first = true;
  std::uint64_t messages = 0;
  auto handle = [&](std::uint8_t op, mcap::Cursor& r, std::uint64_t record_at, bool in_chunk) {
    switch (op) {
      case mcap::kSchema: {
        McapSchema s;
        s.id = r.u16();
        s.name = r.str();
        s.encoding = r.str();
        s.data = r.str();
        if (s.id != 0) schemas_[s.id] = std::move(s);
        break;
      }
      case mcap::kChannel: {
        McapChannel ch;
        ch.id = r.u16();
        ch.schema_id = r.u16();
        ch.topic = r.str();
        ch.message_encoding = r.str();
        ch.metadata = r.string_map();
        if (ch.schema_id != 0 && !schemas_.count(ch.schema_id))
          fail(record_at, "channel " + std::to_string(ch.id) + " ('" + ch.topic +
                              "') names schema " + std::to_string(ch.schema_id) +
                              ", which no earlier record defines");
        channels_[ch.id] = std::move(ch);
        break;
      }
      case mcap::kMessage: {
        McapMessageView m;
        m.channel_id = r.u16();
        m.sequence = r.u32();
        m.log_time = r.u64();
        m.publish_time = r.u64();
        m.data = r.rest();
        if (!channels_.count(m.channel_id))
          fail(record_at,
               "message on channel " + std::to_string(m.channel_id) + ", which is not defined");
        ++messages;
        if (visit) (*visit)(m);
        break;
      }
      case mcap::kMetadata:
        if (in_chunk) fail(record_at, "metadata record inside a chunk");
        {
          std::string name(r.str());
          metadata_[name] = r.string_map();
        }
        break;
      default:
        break;  // indexes and unknown records: nothing a sequential read needs
    }
  };
  try {
    for (;;) {
      if (at + mcap::kRecordPrefix > size_)
        fail(at, "the data section ends without a Data End record");
      const std::string prefix = read_range(in, at, mcap::kRecordPrefix);
      mcap::Cursor p(prefix, at);
      const std::uint8_t op = p.u8();
      const std::uint64_t length = p.u64();
      if (length > size_ - at - mcap::kRecordPrefix)
        fail(at, "record (opcode " + opcode_name(op) + ") of " + std::to_string(length) +
                     " bytes runs past the end of the file (" + std::to_string(size_) +
                     " bytes): truncated or damaged");
      if (first && op != mcap::kHeader) fail(at, "the first record is not a Header");
      const std::string content = read_range(in, at + mcap::kRecordPrefix, length);
      if (op == mcap::kDataEnd) {
        mcap::Cursor r(content, at + mcap::kRecordPrefix);
        const std::uint32_t stored = r.u32();
        if (stored != 0 && stored != data_crc) fail(at, "data section CRC mismatch (damaged file)");
        data_end_ = at;
        break;
      }
      data_crc = mcap::crc32_update(data_crc, prefix.data(), prefix.size());
      data_crc = mcap::crc32_update(data_crc, content.data(), content.size());
      mcap::Cursor r(content, at + mcap::kRecordPrefix);
      if (first) {
        profile_ = r.str();
        library_ = r.str();
        first = false;
      } else if (op == mcap::kChunk) {
        r.u64();
        r.u64();
        const std::uint64_t uncompressed_size = r.u64();
        const std::uint32_t crc = r.u32();
        const std::string compression(r.str());
        const std::uint64_t records_at = r.offset() + 8;
        const std::string_view records = r.take(r.u64());
        if (!compression.empty())
          fail(at,
               "chunk compressed with '" + compression +
                   "', which this reader does not support (Engrais writes uncompressed chunks)");
        if (records.size() != uncompressed_size)
          fail(at, "chunk holds " + std::to_string(records.size()) + " bytes but announces " +
                       std::to_string(uncompressed_size));
        if (crc != 0 && mcap::crc32_update(0, records.data(), records.size()) != crc)
          fail(at, "chunk CRC mismatch (damaged file)");
        mcap::Cursor inner(records, records_at);
        while (!inner.done()) {
          const std::uint64_t inner_at = inner.offset();
          const std::uint8_t inner_op = inner.u8();
          mcap::Cursor ir(inner.take(inner.u64()), inner_at + mcap::kRecordPrefix);
          handle(inner_op, ir, inner_at, true);
        }
      } else {
        handle(op, r, at, false);
      }
      at += mcap::kRecordPrefix + length;
    }
  } catch (const mcap::Cursor::Truncated& t) {
    fail(t.offset, "record cut short (wanted " + std::to_string(t.wanted) +
                       " more bytes than it holds): damaged file");
  }
  message_count_ = messages;
}

void McapReader::for_each_message(const std::function<void(const McapMessageView&)>& visit) const {
  // A second pass over a file already checked once; a copy keeps this method const.
  McapReader again = *this;
  again.schemas_.clear();
  again.channels_.clear();
  again.scan(&visit);
}

}  // namespace engrais::recording
