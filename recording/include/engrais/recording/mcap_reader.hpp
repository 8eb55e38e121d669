#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace engrais::recording {

struct McapSchema {
  std::uint16_t id = 0;
  std::string name;
  std::string encoding;
  std::string data;
};

struct McapChannel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;
  std::map<std::string, std::string> metadata;
};

struct McapMessageView {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;
  std::uint64_t publish_time = 0;
  std::string_view data;  // valid during the callback only
};

struct McapStatistics {
  std::uint64_t message_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

// Reads an MCAP file written by McapWriter or any other writer of uncompressed chunks (or no
// chunks). Opening it checks the whole file (both magics, every record's length, chunk, data and
// summary CRCs), so a truncated or damaged recording is refused before anything is replayed; the
// McapError names the file, the byte offset and what was found there.
class McapReader {
 public:
  explicit McapReader(const std::filesystem::path& path);

  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }
  const std::map<std::uint16_t, McapSchema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, McapChannel>& channels() const { return channels_; }
  const std::map<std::string, std::map<std::string, std::string>>& metadata() const {
    return metadata_;
  }
  const std::optional<McapStatistics>& statistics() const { return statistics_; }
  std::uint64_t message_count() const { return message_count_; }

  // Calls `visit` for every message in file order (McapWriter writes them in log-time order).
  void for_each_message(const std::function<void(const McapMessageView&)>& visit) const;

 private:
  void scan(const std::function<void(const McapMessageView&)>* visit);
  void read_summary(std::uint64_t summary_start, std::uint64_t footer_offset);
  [[noreturn]] void fail(std::uint64_t offset, const std::string& what) const;

  std::filesystem::path path_;
  std::uint64_t size_ = 0;
  std::string profile_, library_;
  std::map<std::uint16_t, McapSchema> schemas_;
  std::map<std::uint16_t, McapChannel> channels_;
  std::map<std::string, std::map<std::string, std::string>> metadata_;
  std::optional<McapStatistics> statistics_;
  std::uint64_t message_count_ = 0;
  std::uint64_t data_end_ = 0;  // offset of the Data End record
};

}  // namespace engrais::recording
