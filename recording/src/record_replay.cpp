#include "engrais/recording/record_replay.hpp"

namespace engrais::recording {

RecordReplay::RecordReplay(composition::Host& host, composition::ClockKind clock,
                           const RecordReplayOptions& options,
                           std::shared_ptr<composition::LogSink> sink) {
  if (!options.replay.empty()) {
    reading_ = std::make_unique<McapReader>(options.replay);
    ReplaySettings settings;
    settings.topics = options.topics;
    settings.rate = options.rate;
    // A graph with a duration of its own keeps it; otherwise the replay ends the run.
    if (host.graph().duration.has_value()) settings.stop_after_end = composition::Duration{-1};
    replayer_ = std::make_unique<Replayer>(host.bus(), *reading_, settings, sink);
  }
  if (!options.record.empty()) {
    recorder_ = std::make_unique<TopicRecorder>(
        host.bus(), host.graph(), options.record,
        options.replay.empty() ? options.topics : std::vector<std::string>{}, clock);
  }
  if (replayer_) replayer_->start();
}

RecordReplay::~RecordReplay() = default;

void RecordReplay::finish() {
  if (recorder_) recorder_->close();
}

}  // namespace engrais::recording
