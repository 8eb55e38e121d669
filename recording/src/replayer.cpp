#include "engrais/recording/replayer.hpp"

#include <algorithm>
#include <map>

#include "engrais/composition/error.hpp"

namespace engrais::recording {

namespace {

bool published_in_graph(const composition::Topic& topic) {
  return std::any_of(topic.uses().begin(), topic.uses().end(), [](const composition::TopicUse& u) {
    return u.role == composition::Endpoint::kPublisher;
  });
}

}  // namespace

Replayer::Replayer(composition::Bus& bus, const McapReader& recording, ReplaySettings settings,
                   std::shared_ptr<composition::LogSink> log_sink)
    : bus_(&bus), settings_(std::move(settings)) {
  logger_ =
      std::make_unique<composition::Logger>("replay", &bus.executor().clock(), std::move(log_sink));
  if (!(settings_.rate > 0)) throw composition::GraphError("--rate must be positive");
  for (const auto& wanted : settings_.topics) {
    const bool recorded = std::any_of(recording.channels().begin(), recording.channels().end(),
                                      [&](const auto& c) { return c.second.topic == wanted; });
    if (!recorded)
      throw composition::GraphError("--topics: the recording has no topic '" + wanted + "'");
  }
  std::map<std::uint16_t, std::size_t> stream_of;
  for (const auto& [id, channel] : recording.channels()) {
    if (!settings_.topics.empty() && std::find(settings_.topics.begin(), settings_.topics.end(),
                                               channel.topic) == settings_.topics.end())
      continue;
    composition::Topic* topic = bus.find(channel.topic);
    if (!topic || !topic->has_local_subscribers() || !topic->type()) {
      if (!settings_.topics.empty())
        throw composition::GraphError("--topics: no component of the graph subscribes to '" +
                                      channel.topic + "'");
      continue;
    }
    if (published_in_graph(*topic))
      throw composition::GraphError("topic '" + channel.topic +
                                    "' is both replayed and published by the graph; remove its "
                                    "publisher from the graph or leave it out with --topics");
    const auto schema = recording.schemas().find(channel.schema_id);
    const std::string recorded_type =
        schema == recording.schemas().end() ? std::string() : schema->second.name;
    if (recorded_type != topic->type()->name || channel.message_encoding != "cdr")
      throw composition::GraphError("topic '" + channel.topic + "' is recorded as " +
                                    (recorded_type.empty() ? "untyped" : recorded_type) + " (" +
                                    channel.message_encoding + ") but the graph uses it as " +
                                    std::string(topic->type()->name) + " (cdr)");
    stream_of[id] = streams_.size();
    streams_.push_back(std::make_unique<Stream>(Stream{topic, CdrCodec(*topic->type())}));
    topics_.push_back(channel.topic);
  }
  recording.for_each_message([&](const McapMessageView& m) {
    auto it = stream_of.find(m.channel_id);
    if (it == stream_of.end()) return;
    messages_.push_back({static_cast<std::int64_t>(m.log_time), it->second, std::string(m.data)});
  });
  // McapWriter writes in log-time order; other writers may not.
  std::stable_sort(messages_.begin(), messages_.end(),
                   [](const Message& a, const Message& b) { return a.time < b.time; });
  const auto clock = recording.metadata().find("engrais");
  const bool recorded_virtual = clock != recording.metadata().end() &&
                                clock->second.count("clock") &&
                                clock->second.at("clock") == "virtual";
  keep_times_ =
      recorded_virtual && dynamic_cast<composition::VirtualExecutor*>(&bus.executor()) != nullptr;
}

Replayer::~Replayer() = default;

composition::Time Replayer::due(const Message& m) const {
  if (keep_times_) return composition::Time(m.time);
  const double offset = static_cast<double>(m.time - messages_.front().time) / settings_.rate;
  return start_ + composition::Time(static_cast<std::int64_t>(offset));
}

void Replayer::start() {
  start_ = bus_->executor().clock().now();
  logger_->info("replaying " + std::to_string(messages_.size()) + " messages on " +
                std::to_string(topics_.size()) + " topics");
  schedule_next();
}

void Replayer::schedule_next() {
  composition::Executor& executor = bus_->executor();
  const composition::Time now = executor.clock().now();
  if (next_ == messages_.size()) {
    if (settings_.stop_after_end < composition::Duration{0}) return;
    timer_ = executor.add_timer(settings_.stop_after_end, [this] {
      bus_->executor().cancel_timer(timer_);
      logger_->info("replay finished: " + std::to_string(published_) + " messages published");
      bus_->executor().request_stop(0);
    });
    return;
  }
  const composition::Duration delay =
      std::max(composition::Duration{0}, due(messages_[next_]) - now);
  // A one-shot timer: cancelled as it fires, then the next one is added.
  timer_ = executor.add_timer(delay, [this] {
    bus_->executor().cancel_timer(timer_);
    publish_due();
    schedule_next();
  });
}

void Replayer::publish_due() {
  const composition::Time now = bus_->executor().clock().now();
  while (next_ < messages_.size() && due(messages_[next_]) <= now) {
    Message& m = messages_[next_++];
    Stream& s = *streams_[m.stream];
    auto message = s.codec.deserialize(m.bytes);
    if (!message) {
      logger_->warn("message " + std::to_string(next_ - 1) + " on '" + s.topic->name() +
                    "' does not decode as " + std::string(s.topic->type()->name) + "; skipped");
      continue;
    }
    s.topic->publish(message);
    ++published_;
    std::string().swap(m.bytes);  // published once: free its bytes
  }
}

}  // namespace engrais::recording
