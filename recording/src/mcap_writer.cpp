#include "engrais/recording/mcap_writer.hpp"

#include "engrais/recording/mcap_error.hpp"
#include "mcap_format.hpp"

namespace engrais::recording {

using mcap::Builder;

McapWriter::McapWriter(const std::filesystem::path& path, Options options)
    : path_(path), options_(std::move(options)) {
  // Like --out, the folder of a recording is made when missing.
  std::error_code ignored;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ignored);
  out_.open(path, std::ios::binary | std::ios::trunc);
  if (!out_) throw McapError(path.string() + ": cannot create the recording file");
  emit(std::string_view(reinterpret_cast<const char*>(mcap::kMagic.data()), mcap::kMagic.size()),
       true);
  Builder header;
  header.str(options_.profile);
  header.str(options_.library);
  Builder record;
  record.record(mcap::kHeader, header.bytes());
  emit(record.bytes(), true);
  check_stream("writing the header");
}

McapWriter::~McapWriter() {
  if (!closed_) {
    try {
      close();
    } catch (const McapError&) {
      // A destructor cannot report it; callers that care call close() themselves.
    }
  }
}

void McapWriter::check_stream(const char* what) {
  if (!out_) throw McapError(path_.string() + ": write failed while " + what + " (disk full?)");
}

void McapWriter::emit(std::string_view bytes, bool data_section) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  // The data section's CRC covers every byte from the start of the file up to the Data End record.
  if (data_section) data_crc_ = mcap::crc32_update(data_crc_, bytes.data(), bytes.size());
  offset_ += bytes.size();
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding,
                                     std::string_view data) {
  const std::uint16_t id = ++schema_count_;  // 0 means "no schema"
  Builder content;
  content.u16(id);
  content.str(name);
  content.str(encoding);
  content.str(data);
  Builder record;
  record.record(mcap::kSchema, content.bytes());
  chunk_ += record.bytes();
  schema_records_ += record.bytes();
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string_view topic,
                                      std::string_view message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  const std::uint16_t id = channel_count_++;
  Builder content;
  content.u16(id);
  content.u16(schema_id);
  content.str(topic);
  content.str(message_encoding);
  content.string_map(metadata);
  Builder record;
  record.record(mcap::kChannel, content.bytes());
  chunk_ += record.bytes();
  channel_records_ += record.bytes();
  return id;
}

void McapWriter::add_metadata(std::string_view name,
                              const std::map<std::string, std::string>& entries) {
  // Metadata records may not sit inside a chunk: close the open one first (it holds the
  // schemas and channels added so far, which must precede their messages anyway).
  if (!chunk_.empty()) flush_chunk();
  Builder content;
  content.str(name);
  content.string_map(entries);
  Builder record;
  record.record(mcap::kMetadata, content.bytes());
  metadata_index_.emplace_back(offset_, std::string(name));
  metadata_lengths_.push_back(record.bytes().size());
  emit(record.bytes(), true);
  check_stream("writing metadata");
}

void McapWriter::write_message(std::uint16_t channel_id, std::uint64_t log_time,
                               std::uint64_t publish_time, const void* data, std::size_t size) {
  if (channel_id >= channel_count_)
    throw McapError(path_.string() + ": message on unknown channel " + std::to_string(channel_id));
  if (message_count_ > 0 && log_time < last_time_)
    throw McapError(path_.string() + ": message log time " + std::to_string(log_time) +
                    " ns goes back before " + std::to_string(last_time_) + " ns");
  Builder content;
  content.u16(channel_id);
  content.u32(channel_sequence_[channel_id]++);
  content.u64(log_time);
  content.u64(publish_time);
  content.raw(std::string_view(static_cast<const char*>(data), size));
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  Builder record;
  record.record(mcap::kMessage, content.bytes());
  chunk_ += record.bytes();
  if (!chunk_has_messages_) chunk_start_ = log_time;
  chunk_has_messages_ = true;
  chunk_end_ = log_time;
  if (message_count_ == 0) first_time_ = log_time;
  last_time_ = log_time;
  ++message_count_;
  ++channel_messages_[channel_id];
  if (chunk_.size() >= options_.chunk_size) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndexEntry entry{};
  entry.start_time = chunk_has_messages_ ? chunk_start_ : 0;
  entry.end_time = chunk_has_messages_ ? chunk_end_ : 0;
  entry.offset = offset_;
  entry.size = chunk_.size();
  Builder content;
  content.u64(entry.start_time);
  content.u64(entry.end_time);
  content.u64(chunk_.size());
  content.u32(mcap::crc32_update(0, chunk_.data(), chunk_.size()));
  content.str("");  // uncompressed: the bytes are already small CDR and the writer stays simple
  content.u64(chunk_.size());
  content.raw(chunk_);
  Builder record;
  record.record(mcap::kChunk, content.bytes());
  entry.length = record.bytes().size();
  emit(record.bytes(), true);

  const std::uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    Builder index;
    index.u16(channel);
    index.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time, at] : entries) {
      index.u64(time);
      index.u64(at);
    }
    Builder index_record;
    index_record.record(mcap::kMessageIndex, index.bytes());
    entry.index_offsets[channel] = offset_;
    emit(index_record.bytes(), true);
  }
  entry.index_length = offset_ - index_start;
  chunks_.push_back(std::move(entry));
  check_stream("writing a chunk");
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
}

void McapWriter::close() {
  if (closed_) return;
  closed_ = true;
  flush_chunk();
  Builder data_end_content;
  data_end_content.u32(data_crc_);
  Builder data_end;
  data_end.record(mcap::kDataEnd, data_end_content.bytes());
  emit(data_end.bytes(), false);

  // Summary, grouped by opcode, each group located by a Summary Offset record.
  const std::uint64_t summary_start = offset_;
  std::uint32_t summary_crc = 0;
  std::vector<std::tuple<std::uint8_t, std::uint64_t, std::uint64_t>> groups;
  auto summary = [&](std::uint8_t opcode, const std::string& bytes) {
    if (bytes.empty()) return;
    groups.emplace_back(opcode, offset_, bytes.size());
    summary_crc = mcap::crc32_update(summary_crc, bytes.data(), bytes.size());
    emit(bytes, false);
  };
  summary(mcap::kSchema, schema_records_);
  summary(mcap::kChannel, channel_records_);
  Builder chunk_indexes;
  for (const auto& c : chunks_) {
    Builder content;
    content.u64(c.start_time);
    content.u64(c.end_time);
    content.u64(c.offset);
    content.u64(c.length);
    Builder offsets;
    for (const auto& [channel, at] : c.index_offsets) {
      offsets.u16(channel);
      offsets.u64(at);
    }
    content.str(offsets.bytes());
    content.u64(c.index_length);
    content.str("");
    content.u64(c.size);
    content.u64(c.size);
    chunk_indexes.record(mcap::kChunkIndex, content.bytes());
  }
  summary(mcap::kChunkIndex, chunk_indexes.bytes());
  Builder metadata_indexes;
  for (std::size_t i = 0; i < metadata_index_.size(); ++i) {
    Builder content;
    content.u64(metadata_index_[i].first);
    content.u64(metadata_lengths_[i]);
    content.str(metadata_index_[i].second);
    metadata_indexes.record(mcap::kMetadataIndex, content.bytes());
  }
  summary(mcap::kMetadataIndex, metadata_indexes.bytes());
  Builder statistics_content;
  statistics_content.u64(message_count_);
  statistics_content.u16(schema_count_);
  statistics_content.u32(channel_count_);
  statistics_content.u32(0);  // attachments
  statistics_content.u32(static_cast<std::uint32_t>(metadata_index_.size()));
  statistics_content.u32(static_cast<std::uint32_t>(chunks_.size()));
  statistics_content.u64(message_count_ ? first_time_ : 0);
  statistics_content.u64(message_count_ ? last_time_ : 0);
  Builder counts;
  for (const auto& [channel, n] : channel_messages_) {
    counts.u16(channel);
    counts.u64(n);
  }
  statistics_content.str(counts.bytes());
  Builder statistics;
  statistics.record(mcap::kStatistics, statistics_content.bytes());
  summary(mcap::kStatistics, statistics.bytes());

  const std::uint64_t summary_offset_start = offset_;
  Builder offsets;
  for (const auto& [opcode, start, length] : groups) {
    Builder content;
    content.u8(opcode);
    content.u64(start);
    content.u64(length);
    offsets.record(mcap::kSummaryOffset, content.bytes());
  }
  summary_crc = mcap::crc32_update(summary_crc, offsets.bytes().data(), offsets.bytes().size());
  emit(offsets.bytes(), false);

  // The summary CRC runs on through the footer's first two fields.
  Builder footer;
  footer.u8(mcap::kFooter);
  footer.u64(mcap::kFooterContent);
  footer.u64(summary_start);
  footer.u64(summary_offset_start);
  summary_crc = mcap::crc32_update(summary_crc, footer.bytes().data(), footer.bytes().size());
  footer.u32(summary_crc);
  footer.raw(
      std::string_view(reinterpret_cast<const char*>(mcap::kMagic.data()), mcap::kMagic.size()));
  emit(footer.bytes(), false);
  out_.flush();
  check_stream("writing the summary");
  out_.close();
}

}  // namespace engrais::recording
