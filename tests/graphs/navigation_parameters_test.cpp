// The robot drives with the navigation validated in simulation: the selector, fuzzy controller
// and FSM of launch_cfg/robot.yaml have the types and parameters of launch_cfg/sim.yaml (their
// hosts and remaps differ by design: on the robot the FSM's command goes to the teleop mixer, and
// only the robot has a heartbeat and a drive mode for the FSM to obey).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "engrais/composition/graph.hpp"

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

}  // namespace

TEST(ShippedGraphs, RobotNavigationHasTheSimulatedParameters) {
  const auto sim = engrais::composition::load_graph(ENGRAIS_LAUNCH_CFG_DIR "/sim.yaml");
  const auto robot = engrais::composition::load_graph(ENGRAIS_LAUNCH_CFG_DIR "/robot.yaml");
  for (const auto& c : sim.components) {
    if (c.type != "engrais::RowSelector" && c.type != "engrais::FuzzyController" &&
        c.type != "engrais::RowFsm") {
      continue;
    }
    const engrais::composition::ComponentSpec* twin = nullptr;
    for (const auto& r : robot.components) {
      if (r.type == c.type) twin = &r;
    }
    ASSERT_NE(twin, nullptr) << c.type << " is missing from robot.yaml";
    // The heartbeat and the drive mode exist only on the robot: these keys differ by design.
    YAML::Node robot_parameters = YAML::Clone(twin->parameters);
    for (const char* key : {"use_heartbeat", "heartbeat_timeout", "use_mode", "initial_mode"})
      robot_parameters.remove(key);
    std::string where;
    EXPECT_TRUE(same_tree(c.parameters, robot_parameters, c.name, where)) << where;
  }
}
