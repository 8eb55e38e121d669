// Graph overlays (`extends:`): a base graph with hosts, placements, parameters, topics and graph
// settings changed, each mistake located in the file that made it; and the shipped split
// simulation, which must stay the simulation itself placed on the robot's hosts.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "engrais/composition/error.hpp"
#include "engrais/composition/graph.hpp"
#include "engrais/composition/host.hpp"
#include "error_of.hpp"
#include "graph_file_fixture.hpp"
#include "test_components.hpp"

namespace engrais::composition {
namespace {

namespace fs = std::filesystem;
using test_support::error_of;
using testing::lines;

class GraphOverlay : public test_support::GraphFileTest {
 protected:
  GraphOverlay() : GraphFileTest("engrais_overlay") {}
  void SetUp() override {
    GraphFileTest::SetUp();
    write("base.yaml", {"graph: {name: base, seed: 3, clock: virtual}",    // 1
                        "hosts: [a, b]",                                   // 2
                        "topics:",                                         // 3
                        "  /n: {type: engrais_msgs/msg/Count, depth: 5}",  // 4
                        "components:",                                     // 5
                        "  - name: amp",                                   // 6
                        "    type: test::NeedsGain",                       // 7
                        "    host: a",                                     // 8
                        "    parameters: {gain: 2}",                       // 9
                        "  - name: lidar",                                 // 10
                        "    type: test::NestedLidar",                     // 11
                        "    host: a",                                     // 12
                        "    parameters:",                                 // 13
                        "      lidar: {range: 4}"});                       // 14
  }
  std::string overlay_error(const std::vector<std::string>& rows) {
    return load_error("overlay.yaml", rows);
  }
  std::string host_error(const std::vector<std::string>& rows) {
    return GraphFileTest::host_error("overlay.yaml", rows);
  }
};

TEST_F(GraphOverlay, ChangesHostsPlacementsParametersTopicsAndGraphSettings) {
  const fs::path path = write(
      "overlay.yaml", {"extends: base.yaml", "graph: {name: split, discovery_server: 127.0.0.1:1}",
                       "hosts: [c, d]", "topics:", "  /n: {type: engrais_msgs/msg/Count, depth: 9}",
                       "place: {amp: c, lidar: d}", "parameters:", "  lidar: {lidar: {range: 7}}",
                       "components:", "  - {name: more, type: test::NeedsGain, host: d,",
                       "     parameters: {gain: 1}}"});
  const GraphSpec g = load_graph(path);
  EXPECT_EQ(g.file, path.string());
  EXPECT_EQ(g.name, "split");
  EXPECT_EQ(g.seed, 3u);                    // kept from the base
  EXPECT_EQ(g.clock, ClockKind::kVirtual);  // kept from the base
  EXPECT_EQ(g.discovery_server, "127.0.0.1:1");
  EXPECT_EQ(g.hosts, (std::vector<std::string>{"c", "d"}));
  EXPECT_EQ(g.qos_of("/n").depth, 9);
  ASSERT_EQ(g.components.size(), 3u);
  EXPECT_EQ(g.components[0].host, "c");
  EXPECT_EQ(g.components[1].host, "d");
  EXPECT_EQ(g.components[2].name, "more");
  EXPECT_EQ(g.components[1].parameters["lidar"]["range"].as<double>(), 7.0);
  EXPECT_EQ(g.components[0].parameters["gain"].as<double>(), 2.0);
  // The base's components keep their places in the base file.
  EXPECT_EQ(g.components[0].origin.rfind((dir_ / "base.yaml").string() + ":6:", 0), 0u)
      << g.components[0].origin;
  EXPECT_EQ(g.components[0].parameters_file, (dir_ / "base.yaml").string());

  HostOptions options;
  options.log_sink = std::make_shared<MemorySink>();
  Host host(g, options);  // in one process: every component is built
  const auto* lidar = dynamic_cast<const testing::NestedLidar*>(host.find_component("lidar"));
  ASSERT_NE(lidar, nullptr);
  EXPECT_EQ(lidar->range(), 7.0);
}

TEST_F(GraphOverlay, OverlaysChainAndAreSameAsTheirWrittenForm) {
  write("middle.yaml", {"extends: base.yaml", "place: {lidar: b}"});
  const fs::path top = write("top.yaml", {"extends: middle.yaml", "parameters: {amp: {gain: 5}}"});
  const GraphSpec g = load_graph(top);
  EXPECT_EQ(g.components[1].host, "b");
  EXPECT_EQ(g.components[0].parameters["gain"].as<double>(), 5.0);
  EXPECT_EQ(g.components[0].parameters_file, (dir_ / "base.yaml").string());
  std::string why;
  EXPECT_TRUE(same_graph(g, parse_graph(write_graph(g), "written.yaml"), &why)) << why;
}

TEST_F(GraphOverlay, ParameterErrorsPointIntoTheFileThatSetTheValue) {
  // A value the overlay set: its own line. A value of the base: the base's line.
  std::string what =
      host_error({"extends: base.yaml", "parameters:", "  lidar:", "    lidar: {rnage: 7}"});
  EXPECT_CONTAINS(what, "overlay.yaml:4:20: component 'lidar' > lidar: unknown parameter 'rnage'");
  what = host_error({"extends: base.yaml", "parameters: {amp: {gain: loud}}"});
  EXPECT_CONTAINS(what, "overlay.yaml:2:26: component 'amp': parameter 'gain': expected a number");
  what = host_error({"extends: base.yaml", "parameters: {lidar: {lidar: {range: x}}}"});
  EXPECT_CONTAINS(what, "overlay.yaml:2:37:");
  write("base.yaml", {"components:", "  - {name: amp, type: test::NeedsGain,",
                      "     parameters: {gain: 1, gian: 2}}"});
  what = host_error({"extends: base.yaml", "parameters: {amp: {gain: 3}}"});
  EXPECT_CONTAINS(what, "base.yaml:3:28: component 'amp': unknown parameter 'gian'");
}

TEST_F(GraphOverlay, MistakesAreLocatedInTheOverlay) {
  EXPECT_CONTAINS(overlay_error({"extends: base.yaml", "place: {amp: z}"}),
                  "overlay.yaml:2:14: component 'amp' placed on unknown host 'z' (hosts: a, b)");
  EXPECT_CONTAINS(overlay_error({"extends: base.yaml", "place: {ampp: a}"}),
                  "overlay.yaml:2:9: place: the base graph has no component 'ampp' "
                  "(components: amp, lidar)");
  EXPECT_CONTAINS(overlay_error({"extends: base.yaml", "place: {amp: a, amp: b}"}),
                  "overlay.yaml:2:17: component 'amp' placed twice");
  EXPECT_CONTAINS(overlay_error({"extends: base.yaml", "parameters: {lidr: {x: 1}}"}),
                  "overlay.yaml:2:14: parameters: the base graph has no component 'lidr'");
  EXPECT_CONTAINS(overlay_error({"extends: base.yaml", "parameters: {amp: 3}"}),
                  "overlay.yaml:2:19: parameters of 'amp' must be a map");
  EXPECT_CONTAINS(overlay_error({"extends: base.yaml", "plaec: {}"}),
                  "overlay.yaml:2:1: unknown key 'plaec' in a graph overlay");
  EXPECT_CONTAINS(overlay_error({"extends: nowhere.yaml"}),
                  "overlay.yaml:1:10: cannot open base graph '");
  EXPECT_CONTAINS(overlay_error({"extends: base.yaml", "graph: {clock: sundial}"}),
                  "overlay.yaml:2:16: clock must be 'virtual' or 'steady'");
  EXPECT_CONTAINS(overlay_error({"extends: base.yaml",
                                 "components:", "  - {name: amp, type: test::NeedsGain}"}),
                  "overlay.yaml:3:12: component name 'amp' used twice");
  // A new host list must still hold the hosts of the components it does not move.
  EXPECT_CONTAINS(overlay_error({"extends: base.yaml", "hosts: [c]", "place: {amp: c}"}),
                  "component 'lidar' (" + (dir_ / "base.yaml").string() +
                      ":10:11) is on host 'a', which is not a host of this graph (hosts: c)");
}

TEST_F(GraphOverlay, LoopsAreRefused) {
  write("x.yaml", {"extends: y.yaml"});
  write("y.yaml", {"extends: x.yaml"});
  EXPECT_CONTAINS(error_of([&] { load_graph(dir_ / "x.yaml"); }),
                  "y.yaml:1:10: extends 'x.yaml' loops back to a graph being loaded");
  write("self.yaml", {"extends: ./self.yaml"});
  EXPECT_CONTAINS(error_of([&] { load_graph(dir_ / "self.yaml"); }), "loops back");
}

// The shipped split simulation is sim.yaml with hosts: the same components, types, remaps and
// parameters, each on the host robot.yaml gives its real counterpart (the field on its own).
TEST(SimSplitGraph, IsTheSimulationPlacedOnTheRobotsHosts) {
  const fs::path dir = fs::path(ENGRAIS_SOURCE_TREE) / "launch_cfg";
  const GraphSpec sim = load_graph(dir / "sim.yaml");
  const GraphSpec split = load_graph(dir / "sim_split.yaml");
  const GraphSpec robot = load_graph(dir / "robot.yaml");
  ASSERT_EQ(split.components.size(), sim.components.size());
  EXPECT_EQ(split.clock, sim.clock);
  EXPECT_EQ(split.seed, sim.seed);
  for (std::size_t i = 0; i < sim.components.size(); ++i) {
    const ComponentSpec& s = sim.components[i];
    const ComponentSpec& p = split.components[i];
    EXPECT_EQ(p.name, s.name);
    EXPECT_EQ(p.type, s.type);
    EXPECT_EQ(p.remaps, s.remaps);
    EXPECT_EQ(YAML::Dump(p.parameters), YAML::Dump(s.parameters)) << s.name;
    ASSERT_FALSE(p.host.empty()) << s.name;
    // The simulation's own components (the field, its referee) have no place on the robot.
    if (s.type == "engrais::SimulatedField" || s.type == "engrais::SimReferee") continue;
    const auto* real = const_cast<GraphSpec&>(robot).find_component(s.name);
    ASSERT_NE(real, nullptr) << s.name;
    EXPECT_EQ(p.host, real->host) << s.name;
  }
  EXPECT_EQ(split.topics.size(), sim.topics.size());
  // tests/graphs builds every host's share (engrais-host --check).
}

}  // namespace
}  // namespace engrais::composition
