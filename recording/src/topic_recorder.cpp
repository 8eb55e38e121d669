#include "engrais/recording/topic_recorder.hpp"

#include <algorithm>
#include <map>

#include "engrais/composition/error.hpp"
#include "engrais/recording/ros2_definitions.hpp"

namespace engrais::recording {

std::string offered_qos_yaml(const composition::TopicQos& qos) {
  // rosbag2's numbering: history 1 keep_last; reliability 1 reliable, 2 best_effort;
  // durability 1 transient_local, 2 volatile; liveliness 1 automatic; zero durations: defaults.
  return "- history: 1\n  depth: " + std::to_string(qos.depth) +
         "\n  reliability: " + std::string(qos.reliable ? "1" : "2") +
         "\n  durability: " + std::string(qos.transient_local ? "1" : "2") +
         "\n  deadline:\n    sec: 0\n    nsec: 0\n  lifespan:\n    sec: 0\n    nsec: 0\n"
         "  liveliness: 1\n  liveliness_lease_duration:\n    sec: 0\n    nsec: 0\n"
         "  avoid_ros_namespace_conventions: false\n";
}

TopicRecorder::TopicRecorder(composition::Bus& bus, const composition::GraphSpec& graph,
                             const std::filesystem::path& file,
                             const std::vector<std::string>& topics, composition::ClockKind clock)
    : clock_(&bus.executor().clock()) {
  for (const auto& name : topics) {
    composition::Topic* t = bus.find(name);
    if (!t || !t->type()) {
      std::string known;
      for (composition::Topic* k : bus.topics())
        if (k->type()) known += (known.empty() ? "" : ", ") + k->name();
      throw composition::GraphError(graph.file + ": --topics: the graph has no topic '" + name +
                                    "' (topics: " + known + ")");
    }
  }
  writer_ =
      std::make_unique<McapWriter>(file, McapWriter::Options{"ros2", "engrais recorder", 1 << 20});
  writer_->add_metadata(
      "engrais", {{"graph", graph.name},
                  {"graph_file", graph.file},
                  {"clock", clock == composition::ClockKind::kVirtual ? "virtual" : "steady"}});
  std::map<std::string, std::uint16_t> schema_ids;
  for (composition::Topic* topic : bus.topics()) {
    if (!topic->type()) continue;
    if (!topics.empty() && std::find(topics.begin(), topics.end(), topic->name()) == topics.end())
      continue;
    const std::string type_name(topic->type()->name);
    auto schema = schema_ids.find(type_name);
    if (schema == schema_ids.end()) {
      schema = schema_ids
                   .emplace(type_name, writer_->add_schema(type_name, "ros2msg",
                                                           ros2_message_definition(type_name)))
                   .first;
    }
    const std::uint16_t id = writer_->add_channel(
        schema->second, topic->name(), "cdr",
        {{"offered_qos_profiles", offered_qos_yaml(graph.qos_of(topic->name()))}});
    channels_.push_back(std::make_unique<Channel>(Channel{id, CdrCodec(*topic->type())}));
    Channel* channel = channels_.back().get();
    recorded_.push_back(topic->name());
    topic->add_subscriber([this, channel](const std::shared_ptr<const void>& message) {
      const std::string_view bytes = channel->codec.serialize(message.get());
      const auto now = std::max<std::int64_t>(0, clock_->now().count());
      writer_->write_message(channel->id, static_cast<std::uint64_t>(now),
                             static_cast<std::uint64_t>(now), bytes.data(), bytes.size());
    });
  }
}

TopicRecorder::~TopicRecorder() = default;

void TopicRecorder::close() {
  writer_->close();
}

}  // namespace engrais::recording
