// Included files (`- include: FILE` in a components list): their components and topics join the
// graph where the include stands, on the include's host, with its parameter and remap overrides;
// every mistake is located in the file that made it.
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

class GraphInclude : public test_support::GraphFileTest {
 protected:
  GraphInclude() : GraphFileTest("engrais_include") {}
  void SetUp() override {
    GraphFileTest::SetUp();
    fs::create_directories(dir_ / "blocks");
    write("blocks/pair.yaml", {"topics:",                                            // 1
                               "  /n: {type: engrais_msgs/msg/Count, depth: 5}",     // 2
                               "components:",                                        // 3
                               "  - name: amp",                                      // 4
                               "    type: test::NeedsGain",                          // 5
                               "    parameters: {gain: 2}",                          // 6
                               "  - name: lidar",                                    // 7
                               "    type: test::NestedLidar",                        // 8
                               "    parameters:",                                    // 9
                               "      lidar: {range: 4}",                            // 10
                               "    remap: {scan: /front/scan, points: /points}"});  // 11
  }
  std::string graph_error(const std::vector<std::string>& rows) {
    return load_error("graph.yaml", rows);
  }
  std::string host_error(const std::vector<std::string>& rows) {
    return GraphFileTest::host_error("graph.yaml", rows);
  }
  std::string pair() const { return (dir_ / "blocks/pair.yaml").string(); }
};

TEST_F(GraphInclude, AddsTheFilesComponentsWhereTheIncludeStandsWithItsOverrides) {
  const fs::path path =
      write("graph.yaml",
            {"hosts: [a, b]", "components:", "  - {name: first, type: test::NeedsGain, host: a,",
             "     parameters: {gain: 1}}", "  - include: blocks/pair.yaml", "    host: b",
             "    parameters: {lidar: {lidar: {range: 7}}}",
             "    remap: {lidar: {scan: /back/scan, out: /o}}",
             "  - {name: last, type: test::NeedsGain, host: a,", "     parameters: {gain: 3}}"});
  const GraphSpec g = load_graph(path);
  ASSERT_EQ(g.components.size(), 4u);
  EXPECT_EQ(g.components[0].name, "first");
  EXPECT_EQ(g.components[1].name, "amp");
  EXPECT_EQ(g.components[2].name, "lidar");
  EXPECT_EQ(g.components[3].name, "last");
  EXPECT_EQ(g.components[1].host, "b");
  EXPECT_EQ(g.components[2].host, "b");
  EXPECT_EQ(g.qos_of("/n").depth, 5);
  // The included components keep their places in the included file.
  EXPECT_EQ(g.components[1].origin.rfind(pair() + ":4:", 0), 0u) << g.components[1].origin;
  EXPECT_EQ(g.components[1].parameters_file, pair());
  const ComponentSpec& lidar = g.components[2];
  EXPECT_EQ(lidar.parameters["lidar"]["range"].as<double>(), 7.0);
  EXPECT_EQ(lidar.parameter_files.at("lidar.range"), path.string());
  EXPECT_EQ(lidar.remaps.at("scan"), "/back/scan");  // replaced
  EXPECT_EQ(lidar.remaps.at("points"), "/points");   // kept
  EXPECT_EQ(lidar.remaps.at("out"), "/o");           // added
  EXPECT_EQ(lidar.remap_origins.at("scan").rfind(path.string() + ":8:", 0), 0u);
  EXPECT_EQ(lidar.remap_origins.at("points").rfind(pair() + ":11:", 0), 0u);
  // The written graph is flat: it reads back the same without the included file.
  std::string why;
  EXPECT_TRUE(same_graph(g, parse_graph(write_graph(g), "written.yaml"), &why)) << why;
}

TEST_F(GraphInclude, TheIncludingFilesTopicReplacesTheIncludedOne) {
  const GraphSpec g =
      load_graph(write("graph.yaml", {"topics:", "  /n: {type: engrais_msgs/msg/Count, depth: 9}",
                                      "components:", "  - include: blocks/pair.yaml"}));
  EXPECT_EQ(g.qos_of("/n").depth, 9);
  write("blocks/other.yaml", {"topics: {/n: {type: engrais_msgs/msg/Count}}", "components: []"});
  EXPECT_CONTAINS(graph_error({"components:", "  - include: blocks/pair.yaml",
                               "  - include: blocks/other.yaml"}),
                  "graph.yaml:3:14: topic '/n' of " + (dir_ / "blocks/other.yaml").string());
}

TEST_F(GraphInclude, IncludesNestAndFollowAnOverlay) {
  write("blocks/outer.yaml",
        {"components:", "  - include: pair.yaml", "    parameters: {amp: {gain: 5}}"});
  write("base.yaml",
        {"hosts: [a, b]", "components:", "  - include: blocks/outer.yaml", "    host: a"});
  const GraphSpec g = load_graph(write("split.yaml", {"extends: base.yaml", "place: {lidar: b}"}));
  ASSERT_EQ(g.components.size(), 2u);
  EXPECT_EQ(g.components[0].parameters["gain"].as<double>(), 5.0);
  EXPECT_EQ(g.components[0].parameter_files.at("gain"), (dir_ / "blocks/outer.yaml").string());
  EXPECT_EQ(g.components[0].host, "a");
  EXPECT_EQ(g.components[1].host, "b");
}

TEST_F(GraphInclude, ParameterErrorsPointIntoTheFileThatSetTheValue) {
  EXPECT_CONTAINS(host_error({"components:", "  - include: blocks/pair.yaml",
                              "    parameters: {amp: {gain: loud}}"}),
                  "graph.yaml:3:30: component 'amp': parameter 'gain': expected a number");
  write("blocks/pair.yaml", {"components:", "  - {name: amp, type: test::NeedsGain,",
                             "     parameters: {gain: 1, gian: 2}}"});
  EXPECT_CONTAINS(host_error({"components:", "  - include: blocks/pair.yaml"}),
                  "blocks/pair.yaml:3:28: component 'amp': unknown parameter 'gian'");
}

TEST_F(GraphInclude, MistakesAreLocated) {
  EXPECT_CONTAINS(graph_error({"components:", "  - include: blocks/pair.yaml", "    hots: a"}),
                  "graph.yaml:3:5: unknown key 'hots' in an include (allowed: host, include, "
                  "namespace, parameters, remap)");
  EXPECT_CONTAINS(graph_error({"components:", "  - include: blocks/nowhere.yaml"}),
                  "graph.yaml:2:14: cannot open included file '");
  EXPECT_CONTAINS(
      graph_error({"hosts: [a]", "components:", "  - include: blocks/pair.yaml", "    host: z"}),
      "graph.yaml:4:11: include on unknown host 'z' (hosts: a)");
  EXPECT_CONTAINS(graph_error({"components:", "  - include: blocks/pair.yaml",
                               "    parameters: {ampp: {gain: 1}}"}),
                  "graph.yaml:3:18: parameters: " + pair() +
                      " has no component 'ampp' (components: amp, lidar)");
  EXPECT_CONTAINS(graph_error({"components:", "  - include: blocks/pair.yaml",
                               "    remap: {lidr: {scan: /s}}"}),
                  "graph.yaml:3:13: remap: " + pair() + " has no component 'lidr'");
  EXPECT_CONTAINS(graph_error({"components:", "  - include: blocks/pair.yaml",
                               "    remap: {lidar: {scan: 's#'}}"}),
                  "graph.yaml:3:27: remap target 's#' holds '#'");
  EXPECT_CONTAINS(graph_error({"components:", "  - {name: amp, type: test::NeedsGain}",
                               "  - include: blocks/pair.yaml"}),
                  "graph.yaml:3:14: component 'amp' of " + pair() + " (" + pair() +
                      ":4:11) is already in the graph");
  write("blocks/hosted.yaml", {"components:", "  - {name: x, type: test::NeedsGain, host: a}"});
  EXPECT_CONTAINS(graph_error({"hosts: [a]", "components:", "  - include: blocks/hosted.yaml"}),
                  "blocks/hosted.yaml:2:44: component 'x' of an included file names a host");
  write("blocks/graph.yaml", {"graph: {name: g}", "components: []"});
  EXPECT_CONTAINS(graph_error({"components:", "  - include: blocks/graph.yaml"}),
                  "blocks/graph.yaml:1:1: unknown key 'graph' in an included file");
  write("blocks/empty.yaml", {"topics: {}"});
  EXPECT_CONTAINS(graph_error({"components:", "  - include: blocks/empty.yaml"}),
                  "blocks/empty.yaml: the included file has no 'components'");
}

TEST_F(GraphInclude, LoopsAreRefused) {
  write("blocks/x.yaml", {"components:", "  - include: y.yaml"});
  write("blocks/y.yaml", {"components:", "  - include: x.yaml"});
  EXPECT_CONTAINS(graph_error({"components:", "  - include: blocks/x.yaml"}),
                  "y.yaml:2:14: include 'x.yaml' loops back to a graph being loaded");
  EXPECT_CONTAINS(graph_error({"components:", "  - include: graph.yaml"}), "loops back");
}

}  // namespace
}  // namespace engrais::composition
