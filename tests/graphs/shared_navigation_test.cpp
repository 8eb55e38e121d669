// The robot drives with the navigation validated in simulation: launch_cfg/sim.yaml and
// launch_cfg/robot.yaml both include launch_cfg/navigation.yaml, the simulation as it is, and the
// robot overrides only what the simulation has no counterpart for (a heartbeat and a drive mode
// for the FSM to obey, and the FSM's command through the teleoperation mixer).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>
#include <string>

#include "engrais/composition/graph.hpp"
#include "engrais/composition/robot_values.hpp"

namespace {

// Structural equality of two YAML trees, whatever their flow or block style; `where` names the
// first difference.
bool same_tree(const YAML::Node& a, const YAML::Node& b, const std::string& path,
               std::string& where) {
  if (a.Type() != b.Type()) {
    where = path + ": present in only one graph or of another kind";
    return false;
  }
  if (a.IsScalar()) {
    if (a.Scalar() == b.Scalar()) return true;
    where = path + ": " + a.Scalar() + " (sim) vs " + b.Scalar() + " (robot)";
    return false;
  }
  if (a.IsSequence()) {
    if (a.size() != b.size()) {
      where = path + ": sequences of different lengths";
      return false;
    }
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!same_tree(a[i], b[i], path + "[" + std::to_string(i) + "]", where)) return false;
    }
    return true;
  }
  if (a.IsMap()) {
    if (a.size() != b.size()) {
      where = path + ": different keys";
      return false;
    }
    for (const auto& kv : a) {
      const std::string key = kv.first.as<std::string>();
      if (!b[key]) {
        where = path + "." + key + ": missing from robot.yaml";
        return false;
      }
      if (!same_tree(kv.second, b[key], path + "." + key, where)) return false;
    }
    return true;
  }
  return true;
}

// The value at a dotted path, or an invalid node (recursive: assigning a YAML::Node variable
// would rebind the node it refers to).
YAML::Node at_path(const YAML::Node& node, const std::string& path) {
  const std::size_t dot = path.find('.');
  const YAML::Node value = node[path.substr(0, dot)];
  if (dot == std::string::npos || !value) return value;
  return at_path(value, path.substr(dot + 1));
}

std::string canonical(const std::string& path) {
  return std::filesystem::weakly_canonical(path).string();
}

}  // namespace

TEST(ShippedGraphs, RobotAndSimulationIncludeOneNavigation) {
  using engrais::composition::ComponentSpec;
  const auto sim = engrais::composition::load_graph(ENGRAIS_LAUNCH_CFG_DIR "/sim.yaml");
  const auto robot = engrais::composition::load_graph(ENGRAIS_LAUNCH_CFG_DIR "/robot.yaml");
  const std::string navigation = canonical(ENGRAIS_LAUNCH_CFG_DIR "/navigation.yaml");
  const std::string description = canonical(ENGRAIS_LAUNCH_CFG_DIR "/robot_description.yaml");
  const std::set<std::string> robot_only_parameters{"use_heartbeat", "heartbeat_timeout",
                                                    "use_mode", "initial_mode"};
  const std::set<std::string> robot_only_ports{"wheel_command", "heartbeat", "mode"};
  std::size_t shared = 0;
  for (const ComponentSpec& c : sim.components) {
    if (c.parameters_file.empty() || canonical(c.parameters_file) != navigation) continue;
    ++shared;
    // Values set outside navigation.yaml: the robot description's (checked below) and overrides.
    const auto overrides = [&](const ComponentSpec& spec) {
      std::set<std::string> keys;
      for (const auto& [key, file] : spec.parameter_files) {
        if (canonical(file) != description) keys.insert(key);
      }
      return keys;
    };
    EXPECT_TRUE(overrides(c).empty()) << c.name << ": sim.yaml overrides a navigation value";
    const ComponentSpec* twin = nullptr;
    for (const auto& r : robot.components) {
      if (r.name == c.name) twin = &r;
    }
    ASSERT_NE(twin, nullptr) << c.name << " is missing from robot.yaml";
    EXPECT_EQ(twin->type, c.type);
    ASSERT_FALSE(twin->parameters_file.empty()) << c.name;
    EXPECT_EQ(canonical(twin->parameters_file), navigation) << c.name;
    for (const auto& key : overrides(*twin))
      EXPECT_TRUE(robot_only_parameters.count(key))
          << c.name << "." << key << ": robot.yaml overrides a value validated in simulation";
    YAML::Node robot_parameters = YAML::Clone(twin->parameters);
    for (const auto& key : robot_only_parameters) robot_parameters.remove(key);
    std::string where;
    EXPECT_TRUE(same_tree(c.parameters, robot_parameters, c.name, where)) << where;
    for (const auto& [port, topic] : twin->remaps) {
      if (robot_only_ports.count(port)) continue;
      EXPECT_EQ(c.remaps.count(port) ? c.remaps.at(port) : "", topic) << c.name << "." << port;
    }
  }
  EXPECT_EQ(shared, 4u);  // obstacles, selector, fuzzy, fsm
}

// Both graphs describe one robot (launch_cfg/robot_description.yaml): every component that needs
// the lidars' mounts, the track or the body takes them from it, none writes them again.
TEST(ShippedGraphs, RobotAndSimulationDescribeOneRobot) {
  const std::string description = canonical(ENGRAIS_LAUNCH_CFG_DIR "/robot_description.yaml");
  const YAML::Node robot = YAML::LoadFile(description)["robot"];
  std::size_t filled = 0;
  for (const char* graph : {"/sim.yaml", "/robot.yaml", "/sim_split.yaml"}) {
    const auto g = engrais::composition::load_graph(std::string(ENGRAIS_LAUNCH_CFG_DIR) + graph);
    for (const auto& c : g.components) {
      for (const auto& v : engrais::composition::RobotValueRegistry::global().values_of(c.type)) {
        const YAML::Node expected = at_path(robot, v.robot_key);
        const YAML::Node got = at_path(c.parameters, v.parameter_key);
        ASSERT_TRUE(expected) << v.robot_key << " missing from robot_description.yaml";
        ASSERT_TRUE(got) << graph << " " << c.name << ": " << v.parameter_key << " not filled";
        EXPECT_EQ(got.Scalar(), expected.Scalar())
            << graph << " " << c.name << "." << v.parameter_key;
        ASSERT_TRUE(c.parameter_files.count(v.parameter_key))
            << graph << " " << c.name << "." << v.parameter_key << " written in the graph";
        EXPECT_EQ(canonical(c.parameter_files.at(v.parameter_key)), description);
        ++filled;
      }
    }
  }
  // sim: field 13, obstacles 8, selector 8 (mounts and frame ids), fsm 1; robot: obstacles,
  // selector, fsm, mixer 1, live view 4; sim_split as sim.
  EXPECT_EQ(filled, 30u + 22u + 30u);
}
