#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "engrais/composition/bus.hpp"
#include "engrais/composition/graph.hpp"
#include "engrais/recording/cdr_codec.hpp"
#include "engrais/recording/mcap_writer.hpp"

namespace engrais::recording {

// Records a graph's topics into an MCAP file in the ROS 2 profile: one channel per topic with
// its ros2msg schema, CDR messages stamped with the graph clock (log and publish time), and a
// metadata record "engrais" naming the graph and its clock so a replay can keep virtual times.
// It listens as one more local subscriber, so it sees local publications and topics arriving
// over Fast DDS alike, on the executor's thread.
class TopicRecorder {
 public:
  // `topics` empty: every topic of the graph. A named topic that the graph does not have is a
  // GraphError. Attach after the host is built and before it runs.
  TopicRecorder(composition::Bus& bus, const composition::GraphSpec& graph,
                const std::filesystem::path& file, const std::vector<std::string>& topics,
                composition::ClockKind clock);
  ~TopicRecorder();
  TopicRecorder(const TopicRecorder&) = delete;
  TopicRecorder& operator=(const TopicRecorder&) = delete;

  // Writes the summary and footer; throws McapError when the disk refused.
  void close();
  std::uint64_t message_count() const { return writer_->message_count(); }
  std::uint64_t bytes_written() const { return writer_->bytes_written(); }
  const std::vector<std::string>& topics() const { return recorded_; }

 private:
  struct Channel {
    std::uint16_t id;
    CdrCodec codec;
  };
  std::unique_ptr<McapWriter> writer_;  // opened once the topics are known to be valid
  const composition::Clock* clock_;
  std::vector<std::unique_ptr<Channel>> channels_;
  std::vector<std::string> recorded_;
};

// The ROS 2 "offered_qos_profiles" YAML of a topic's graph QoS, which rosbag2 expects in every
// channel's metadata.
std::string offered_qos_yaml(const composition::TopicQos& qos);

}  // namespace engrais::recording
