#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engrais/composition/bus.hpp"
#include "engrais/composition/logger.hpp"
#include "engrais/recording/cdr_codec.hpp"
#include "engrais/recording/mcap_reader.hpp"

namespace engrais::recording {

struct ReplaySettings {
  std::vector<std::string> topics;  // empty: every recorded topic that the graph subscribes to
  double rate = 1.0;                // on the steady clock: 2 plays twice as fast
  // Ask the executor to stop this long after the last message (the graph's timers would run on
  // for ever on the virtual clock); negative: keep running.
  composition::Duration stop_after_end = std::chrono::seconds(1);
};

// Publishes a recording's messages into a graph's topics at their recorded times. On the virtual
// clock a recording made on the virtual clock keeps its times exactly, so a simulated run replayed
// through the same components gives the same outputs; otherwise the recording's first message is
// published at once and the rest keep their spacing (divided by the rate in real time).
class Replayer {
 public:
  // Throws GraphError when a recorded topic to replay is also published by the graph, has a
  // different type there, or (when named in settings.topics) is not in the recording.
  Replayer(composition::Bus& bus, const McapReader& recording, ReplaySettings settings,
           std::shared_ptr<composition::LogSink> log_sink);
  ~Replayer();
  Replayer(const Replayer&) = delete;
  Replayer& operator=(const Replayer&) = delete;

  // Schedules the first message on the bus's executor; call once, before the executor runs.
  void start();
  std::uint64_t published() const { return published_; }
  std::size_t message_count() const { return messages_.size(); }
  const std::vector<std::string>& topics() const { return topics_; }

 private:
  struct Stream {
    composition::Topic* topic;
    CdrCodec codec;
  };
  struct Message {
    std::int64_t time;  // ns, recorded log time
    std::size_t stream;
    std::string bytes;
  };
  composition::Time due(const Message& m) const;
  void schedule_next();
  void publish_due();

  composition::Bus* bus_;
  ReplaySettings settings_;
  std::vector<std::unique_ptr<Stream>> streams_;
  std::vector<Message> messages_;
  std::vector<std::string> topics_;
  std::unique_ptr<composition::Logger> logger_;
  bool keep_times_ = false;
  composition::Time start_{0};
  std::size_t next_ = 0;
  std::uint64_t published_ = 0;
  composition::TimerQueue::Id timer_ = 0;
};

}  // namespace engrais::recording
