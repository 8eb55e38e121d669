#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "engrais/composition/host.hpp"
#include "engrais/recording/mcap_reader.hpp"
#include "engrais/recording/replayer.hpp"
#include "engrais/recording/topic_recorder.hpp"

namespace engrais::recording {

struct RecordReplayOptions {
  std::filesystem::path record;     // empty: no recording
  std::filesystem::path replay;     // empty: no replay
  std::vector<std::string> topics;  // both: only these topics (empty: all)
  double rate = 1.0;
};

// The command-line recording and replay of engrais-host and engrais-sim around one Host: built
// after the host (the replay file is read and checked first) and finished after Host::run().
class RecordReplay {
 public:
  RecordReplay(composition::Host& host, composition::ClockKind clock,
               const RecordReplayOptions& options, std::shared_ptr<composition::LogSink> sink);
  ~RecordReplay();
  // Closes the recording (summary and footer); throws McapError when the disk refused.
  void finish();
  const TopicRecorder* recorder() const { return recorder_.get(); }
  const Replayer* replayer() const { return replayer_.get(); }

 private:
  std::unique_ptr<McapReader> reading_;
  std::unique_ptr<Replayer> replayer_;
  std::unique_ptr<TopicRecorder> recorder_;
};

}  // namespace engrais::recording
