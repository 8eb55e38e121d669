// The graph's robot section: its values fill the keys that component types take from it (a
// block's own value wins), from the graph, a robot description file it includes, or an overlay;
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

class GraphRobot : public test_support::GraphFileTest {
 protected:
  GraphRobot() : GraphFileTest("engrais_robot") {}
  void SetUp() override {
    GraphFileTest::SetUp();
    write("description.yaml", {"robot:",                                            // 1
                               "  track: 0.6",                                      // 2
                               "  lidars:",                                         // 3
                               "    front: {frame_id: f, x: 0.4, y: 0, yaw: 0}"});  // 4
  }
  std::string graph_error(const std::vector<std::string>& rows) {
    return load_error("graph.yaml", rows);
  }
  // The two components' (track, lidar.x) as built.
  std::pair<double, double> built(const GraphSpec& g, const std::string& name) {
    HostOptions options;
    options.log_sink = std::make_shared<MemorySink>();
    Host host(g, options);
    const auto* w = dynamic_cast<const testing::Wheeled*>(host.find_component(name));
    if (!w) return {-1, -1};
    return {w->track(), w->lidar_x()};
  }
};

TEST_F(GraphRobot, FillsTheKeysTheTypesTakeUnlessTheBlockGivesThem) {
  const fs::path path = write(
      "graph.yaml", {"robot:", "  track: 0.5", "  lidars: {front: {x: 0.3}}",
                     "components:", "  - {name: plain, type: test::Wheeled}",
                     "  - {name: own, type: test::Wheeled,", "     parameters: {track: 0.7}}",
                     "  - {name: amp, type: test::NeedsGain,", "     parameters: {gain: 1}}"});
  const GraphSpec g = load_graph(path);
  EXPECT_EQ(built(g, "plain"), std::make_pair(0.5, 0.3));
  EXPECT_EQ(built(g, "own"), std::make_pair(0.7, 0.3));
  EXPECT_EQ(g.components[0].parameter_files.at("track"), path.string());
  EXPECT_EQ(g.components[1].parameter_files.count("track"), 0u);
  EXPECT_FALSE(g.components[2].parameters["track"]);  // a type that takes nothing
  // The written graph holds the filled values and reads back the same.
  std::string why;
  EXPECT_TRUE(same_graph(g, parse_graph(write_graph(g), "written.yaml"), &why)) << why;
}

TEST_F(GraphRobot, ADescriptionFileIsIncludedAndItsValuesOverridden) {
  write("base.yaml", {"robot: {include: description.yaml, track: 0.9}",
                      "components:", "  - {name: w, type: test::Wheeled}"});
  EXPECT_EQ(built(load_graph(dir_ / "base.yaml"), "w"), std::make_pair(0.9, 0.4));
  const GraphSpec g = load_graph(
      write("over.yaml", {"extends: base.yaml", "robot:", "  lidars: {front: {x: 0.1}}"}));
  EXPECT_EQ(built(g, "w"), std::make_pair(0.9, 0.1));
  EXPECT_EQ(g.components[0].parameter_files.at("lidar.x"), (dir_ / "over.yaml").string());
}

TEST_F(GraphRobot, AFilledValueTheComponentRefusesIsReportedAtTheRobotSection) {
  // The loader takes any finite mount; the component asks more of it.
  write("description.yaml", {"robot:", "  lidars: {front: {x: 7}}"});
  const GraphSpec g =
      load_graph(write("graph.yaml", {"robot: {include: description.yaml}",
                                      "components:", "  - {name: w, type: test::Wheeled}"}));
  EXPECT_CONTAINS(error_of([&] { built(g, "w"); }),
                  "description.yaml:2:23: component 'w' > lidar: parameter 'x': must be less "
                  "than 5 m");
}

TEST_F(GraphRobot, MistakesAreLocated) {
  EXPECT_CONTAINS(graph_error({"robot: {trak: 0.5}", "components: []"}),
                  "graph.yaml:1:9: unknown key 'trak' in 'robot' (allowed: body, include, "
                  "lidars, track, wheel_radius, wheel_width)");
  EXPECT_CONTAINS(graph_error({"robot: {track: -0.5}", "components: []"}),
                  "graph.yaml:1:16: track must be a positive length in metres");
  EXPECT_CONTAINS(graph_error({"robot: {body: {length: 1, hieght: 2}}", "components: []"}),
                  "graph.yaml:1:27: unknown key 'hieght' in 'robot.body'");
  EXPECT_CONTAINS(graph_error({"robot:", "  lidars: {front: {x: 0, z: 1}}", "components: []"}),
                  "graph.yaml:2:26: unknown key 'z' in 'robot.lidars.front'");
  EXPECT_CONTAINS(graph_error({"robot:", "  lidars: {front: {yaw: left}}", "components: []"}),
                  "graph.yaml:2:25: lidars.front.yaw: cannot read 'left'");
  EXPECT_CONTAINS(graph_error({"robot:", "  lidars: {front: {frame_id: ''}}", "components: []"}),
                  "graph.yaml:2:30: lidars.front.frame_id must not be empty");
  EXPECT_CONTAINS(graph_error({"robot:", "  lidars: {front: {x: .inf}}", "components: []"}),
                  "graph.yaml:2:23: lidars.front.x must be a finite number");
  EXPECT_CONTAINS(graph_error({"robot:", "  lidars: [front]", "components: []"}),
                  "graph.yaml:2:11: robot.lidars must be a map");
  EXPECT_CONTAINS(graph_error({"robot: {include: nowhere.yaml}", "components: []"}),
                  "graph.yaml:1:18: cannot open included file '");
  write("bad.yaml", {"track: 0.5"});
  EXPECT_CONTAINS(graph_error({"robot: {include: bad.yaml}", "components: []"}),
                  "bad.yaml: a robot description file holds a 'robot:' section");
  write("block.yaml", {"robot: {track: 1}", "components: []"});
  EXPECT_CONTAINS(graph_error({"components:", "  - include: block.yaml"}),
                  "block.yaml:1:1: unknown key 'robot' in an included file");
  write("loop.yaml", {"robot: {include: loop.yaml}"});
  EXPECT_CONTAINS(graph_error({"robot: {include: loop.yaml}", "components: []"}), "loops back");
}

}  // namespace
}  // namespace engrais::composition
