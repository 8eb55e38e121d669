// The MCAP writer and reader on small files: a round trip, and the damaged files that a replay
// must refuse with an error naming what is wrong.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "engrais/recording/mcap_error.hpp"
#include "engrais/recording/mcap_reader.hpp"
#include "engrais/recording/mcap_writer.hpp"

namespace engrais::recording {
namespace {

std::filesystem::path scratch(const std::string& name) {
  return std::filesystem::path(::testing::TempDir()) / ("engrais_mcap_" + name + ".mcap");
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void spill(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Three channels over two schemas, with a chunk size small enough to give several chunks.
std::filesystem::path write_sample(const std::string& name) {
  const auto path = scratch(name);
  McapWriter writer(path, McapWriter::Options{"ros2", "test", 256});
  writer.add_metadata("engrais", {{"clock", "virtual"}});
  const auto a = writer.add_schema("pkg/msg/A", "ros2msg", "int32 x\n");
  const auto b = writer.add_schema("pkg/msg/B", "ros2msg", "float64 y\n");
  const auto c0 = writer.add_channel(a, "/a", "cdr", {{"k", "v"}});
  const auto c1 = writer.add_channel(b, "/b", "cdr", {});
  const auto c2 = writer.add_channel(a, "/quiet", "cdr", {});
  (void)c2;
  for (int i = 0; i < 40; ++i) {
    const std::string payload = "message-" + std::to_string(i);
    writer.write_message(i % 3 == 0 ? c1 : c0, 1000 + 10 * static_cast<std::uint64_t>(i),
                         1000 + 10 * static_cast<std::uint64_t>(i), payload.data(), payload.size());
  }
  writer.close();
  return path;
}

TEST(McapFile, RoundTripKeepsSchemasChannelsMessagesAndStatistics) {
  const auto path = write_sample("round_trip");
  const McapReader reader(path);
  EXPECT_EQ(reader.profile(), "ros2");
  ASSERT_EQ(reader.schemas().size(), 2u);
  EXPECT_EQ(reader.schemas().at(2).name, "pkg/msg/B");
  EXPECT_EQ(reader.schemas().at(2).data, "float64 y\n");
  ASSERT_EQ(reader.channels().size(), 3u);
  EXPECT_EQ(reader.channels().at(0).metadata.at("k"), "v");
  EXPECT_EQ(reader.channels().at(2).topic, "/quiet");
  EXPECT_EQ(reader.metadata().at("engrais").at("clock"), "virtual");
  ASSERT_TRUE(reader.statistics().has_value());
  EXPECT_EQ(reader.statistics()->message_count, 40u);
  EXPECT_GT(reader.statistics()->chunk_count, 2u);
  EXPECT_EQ(reader.statistics()->channel_message_counts.at(1), 14u);
  EXPECT_EQ(reader.statistics()->message_start_time, 1000u);
  EXPECT_EQ(reader.statistics()->message_end_time, 1390u);
  int seen = 0;
  reader.for_each_message([&](const McapMessageView& m) {
    EXPECT_EQ(m.data, "message-" + std::to_string(seen));
    EXPECT_EQ(m.log_time, 1000 + 10 * static_cast<std::uint64_t>(seen));
    ++seen;
  });
  EXPECT_EQ(seen, 40);
}

std::string error_of(const std::filesystem::path& path) {
  try {
    McapReader reader(path);
  } catch (const McapError& e) {
    return e.what();
  }
  return "";
}

TEST(McapFile, TruncatedFileIsRefusedAsTruncated) {
  const std::string bytes = slurp(write_sample("whole"));
  for (std::size_t keep :
       {std::size_t{0}, std::size_t{5}, std::size_t{60}, bytes.size() / 2, bytes.size() - 1}) {
    const auto path = scratch("truncated");
    spill(path, bytes.substr(0, keep));
    const std::string error = error_of(path);
    EXPECT_NE(error.find(path.string()), std::string::npos) << keep << ": " << error;
    if (keep >= 8) {
      EXPECT_NE(error.find("truncated"), std::string::npos) << keep << ": " << error;
    }
  }
}

TEST(McapFile, FlippedByteInAChunkIsACrcMismatch) {
  std::string bytes = slurp(write_sample("to_damage"));
  const auto at = bytes.find("message-7");
  ASSERT_NE(at, std::string::npos);
  bytes[at + 8] = 'X';
  const auto path = scratch("damaged");
  spill(path, bytes);
  const std::string error = error_of(path);
  EXPECT_NE(error.find("chunk CRC mismatch"), std::string::npos) << error;
}

TEST(McapFile, RecordLengthPastTheEndIsNamedWithItsOffset) {
  std::string bytes = slurp(write_sample("to_break"));
  // The Header record starts right after the 8-byte magic; give it an absurd length.
  bytes[8 + 1 + 6] = '\x7f';
  const auto path = scratch("broken_length");
  spill(path, bytes);
  const std::string error = error_of(path);
  EXPECT_NE(error.find("byte 8:"), std::string::npos) << error;
  EXPECT_NE(error.find("runs past the end"), std::string::npos) << error;
}

TEST(McapFile, NotAnMcapFile) {
  const auto path = scratch("text");
  spill(path, "t,x,y,yaw\n0,0,0,0\n");
  EXPECT_NE(error_of(path).find("not an MCAP file"), std::string::npos);
  EXPECT_NE(error_of(scratch("does_not_exist")).find("cannot read"), std::string::npos);
}

}  // namespace
}  // namespace engrais::recording
