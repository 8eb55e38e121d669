// Each shipped graph's ports resolve to the topics recorded in tests/graphs/resolved_topics/: the
// topic names are recorded in runs, bridged to Foxglove and named by tests and tools, so a change
// of a graph file's layout (namespaces, includes) must leave every one where it was. A deliberate
// change of a topic updates the file: the failing test writes the graph's map next to itself.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "engrais/composition/graph.hpp"
#include "engrais/composition/host.hpp"

namespace {

// "component port topic" lines, sorted by component and port.
std::string port_topic_lines(const engrais::composition::GraphSpec& graph) {
  const auto check = engrais::composition::check_graph(graph, false);
  std::string out;
  for (const auto& [component, ports] : check.port_topics) {
    for (const auto& [port, topic] : ports) out += component + " " + port + " " + topic + "\n";
  }
  return out;
}

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class ResolvedTopics : public testing::TestWithParam<const char*> {};

TEST_P(ResolvedTopics, AreTheRecordedOnes) {
  const std::string graph = GetParam();
  const std::string got = port_topic_lines(
      engrais::composition::load_graph(ENGRAIS_LAUNCH_CFG_DIR "/" + graph + ".yaml"));
  const std::string expected = file_text(ENGRAIS_RESOLVED_TOPICS_DIR "/" + graph + ".txt");
  if (got != expected) {
    std::ofstream(graph + ".resolved_topics.txt") << got;
    ADD_FAILURE() << graph << ".yaml resolves its ports to other topics than "
                  << ENGRAIS_RESOLVED_TOPICS_DIR "/" << graph << ".txt; the graph's are in "
                  << graph << ".resolved_topics.txt (the test's working folder):\n"
                  << got;
  }
}

// A graph written back (engrais-calibrate --write-graph) holds no include and no outer
// namespace: each component's namespace and remaps are written resolved, to the same topics.
TEST_P(ResolvedTopics, AreTheSameInTheGraphWrittenBack) {
  using namespace engrais::composition;
  const GraphSpec graph =
      load_graph(ENGRAIS_LAUNCH_CFG_DIR "/" + std::string(GetParam()) + ".yaml");
  const GraphSpec written = parse_graph(write_graph(graph), "written.yaml");
  std::string why;
  EXPECT_TRUE(same_graph(graph, written, &why)) << why;
  EXPECT_EQ(port_topic_lines(written), port_topic_lines(graph));
}

INSTANTIATE_TEST_SUITE_P(ShippedGraphs, ResolvedTopics,
                         testing::Values("sim", "sim_split", "robot", "robot_secure", "demo"));

}  // namespace
