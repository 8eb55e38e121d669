#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace engrais::recording {

// Writes an MCAP file: messages in uncompressed chunks with their message indexes, then the
// summary (schemas, channels, chunk indexes, metadata indexes, statistics) and its offsets, so
// readers can both stream the file and seek in it. Messages must come in non-decreasing log time
// (one executor thread publishes them). Not thread-safe.
class McapWriter {
 public:
  struct Options {
    std::string profile = "ros2";
    std::string library = "engrais";
    std::size_t chunk_size = 1 << 20;  // bytes of records before a chunk is closed
  };

  McapWriter(const std::filesystem::path& path, Options options);
  McapWriter(const std::filesystem::path& path) : McapWriter(path, Options{}) {}
  ~McapWriter();  // closes the file if close() was not called (errors are then lost)
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic,
                            std::string_view message_encoding,
                            const std::map<std::string, std::string>& metadata);
  void add_metadata(std::string_view name, const std::map<std::string, std::string>& entries);
  void write_message(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
                     const void* data, std::size_t size);
  // Writes the last chunk, the summary and the footer; throws McapError if the disk refused.
  void close();

  std::uint64_t message_count() const { return message_count_; }
  std::uint64_t bytes_written() const { return offset_; }

 private:
  struct ChunkIndexEntry {
    std::uint64_t start_time, end_time, offset, length;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    std::uint64_t index_length, size;
  };
  void emit(std::string_view bytes, bool data_section);
  void flush_chunk();
  void check_stream(const char* what);

  std::filesystem::path path_;
  Options options_;
  std::ofstream out_;
  bool closed_ = false;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;

  std::string schema_records_;   // for the summary
  std::string channel_records_;  // for the summary
  std::uint16_t schema_count_ = 0;
  std::uint16_t channel_count_ = 0;
  std::vector<std::pair<std::uint64_t, std::string>> metadata_index_;  // (offset+length, name)
  std::vector<std::uint64_t> metadata_lengths_;

  std::string chunk_;  // records of the open chunk
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_has_messages_ = false;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<ChunkIndexEntry> chunks_;

  std::map<std::uint16_t, std::uint64_t> channel_messages_;
  std::map<std::uint16_t, std::uint32_t> channel_sequence_;
  std::uint64_t message_count_ = 0;
  std::uint64_t first_time_ = 0, last_time_ = 0;
};

}  // namespace engrais::recording
