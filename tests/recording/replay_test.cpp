// A simulated run recorded to MCAP and replayed through the same filters and findlines gives the
// same lines bit for bit; the replay refuses a graph that publishes a replayed topic itself.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <map>

#include "engrais/composition/error.hpp"
#include "engrais/composition/host.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/recording/cdr_codec.hpp"
#include "engrais/recording/replayer.hpp"
#include "engrais/recording/topic_recorder.hpp"

namespace engrais::recording {
namespace {

using composition::GraphSpec;
using composition::Host;
using composition::HostOptions;
using LineSet = engrais_msgs::msg::LineSet;

const std::filesystem::path kSimGraph = ENGRAIS_SOURCE_TREE "/launch_cfg/sim.yaml";

HostOptions quiet(double seconds) {
  HostOptions o;
  o.log_sink = std::make_shared<composition::MemorySink>();
  o.duration = composition::from_seconds(seconds);
  return o;
}

GraphSpec only(GraphSpec graph, const std::vector<std::string>& names) {
  // Copies into a new vector: assigning a ComponentSpec (as erase would) assigns through its
  // YAML::Node, which rewrites the parameters of the component it lands on.
  std::vector<composition::ComponentSpec> kept;
  for (const auto& c : graph.components)
    if (std::find(names.begin(), names.end(), c.name) != names.end()) kept.push_back(c);
  graph.components.swap(kept);
  return graph;
}

// Every line of every set, field by field, as raw bits.
std::vector<std::uint64_t> bits_of(const std::vector<std::shared_ptr<const LineSet>>& sets) {
  std::vector<std::uint64_t> out;
  auto put = [&](double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    out.push_back(b);
  };
  for (const auto& s : sets) {
    out.push_back(s->lines().size());
    for (const auto& l : s->lines()) {
      put(l.slope());
      put(l.intercept());
      put(l.x_min());
      put(l.x_max());
      put(l.energy());
      out.push_back(l.support());
      out.push_back(l.predicted());
    }
  }
  return out;
}

std::filesystem::path record_sim_run(double seconds) {
  // One file per test and process: the tests of this file run concurrently under ctest.
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto file =
      std::filesystem::path(::testing::TempDir()) /
      ("engrais_replay_" + std::string(test->name()) + "_" + std::to_string(::getpid()) + ".mcap");
  Host host(composition::load_graph(kSimGraph), quiet(seconds));
  TopicRecorder recorder(host.bus(), host.graph(), file, {}, composition::ClockKind::kVirtual);
  host.run();
  recorder.close();
  return file;
}

TEST(Replay, RecordedSimulatedRunThroughFindlinesGivesTheSameLinesBitForBit) {
  const auto file = record_sim_run(12.0);
  const McapReader recording(file);

  std::map<std::string, std::vector<std::shared_ptr<const LineSet>>> recorded;
  CdrCodec codec(composition::type_support_for<LineSet>());
  recording.for_each_message([&](const McapMessageView& m) {
    const std::string& topic = recording.channels().at(m.channel_id).topic;
    if (topic != "/front/lines" && topic != "/back/lines") return;
    recorded[topic].push_back(std::static_pointer_cast<const LineSet>(codec.deserialize(m.data)));
  });
  ASSERT_GT(recorded["/front/lines"].size(), 300u);  // 40 Hz for 12 s

  GraphSpec graph = only(composition::load_graph(kSimGraph),
                         {"filter_front", "filter_back", "findlines_front", "findlines_back"});
  Host host(std::move(graph), quiet(60.0));
  std::map<std::string, std::vector<std::shared_ptr<const LineSet>>> replayed;
  for (const std::string topic : {"/front/lines", "/back/lines"}) {
    host.bus().find(topic)->add_subscriber(
        [&replayed, topic](const std::shared_ptr<const void>& m) {
          replayed[topic].push_back(std::static_pointer_cast<const LineSet>(m));
        });
  }
  ReplaySettings settings;
  settings.topics = {"/front/scan", "/back/scan"};
  Replayer replayer(host.bus(), recording, settings, std::make_shared<composition::MemorySink>());
  replayer.start();
  host.run();

  EXPECT_EQ(replayer.published(), replayer.message_count());
  for (const std::string topic : {"/front/lines", "/back/lines"}) {
    ASSERT_EQ(replayed[topic].size(), recorded[topic].size()) << topic;
    const auto want = bits_of(recorded[topic]);
    // One count per set plus seven values per line: more than the counts means lines were found.
    EXPECT_GT(want.size(), recorded[topic].size() + 7 * 50) << topic << ": hardly any lines";
    EXPECT_EQ(bits_of(replayed[topic]), want) << topic;
    for (std::size_t i = 0; i < recorded[topic].size(); ++i) {
      ASSERT_EQ(replayed[topic][i]->header().stamp().sec(),
                recorded[topic][i]->header().stamp().sec());
      ASSERT_EQ(replayed[topic][i]->header().stamp().nanosec(),
                recorded[topic][i]->header().stamp().nanosec());
    }
  }
}

TEST(Replay, TopicPublishedByTheGraphItselfIsRefused) {
  const auto file = record_sim_run(1.0);
  const McapReader recording(file);
  Host host(composition::load_graph(kSimGraph), quiet(1.0));
  try {
    Replayer replayer(host.bus(), recording, {}, std::make_shared<composition::MemorySink>());
    FAIL() << "replayed a topic that the simulated field publishes";
  } catch (const composition::GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("both replayed and published"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace engrais::recording
