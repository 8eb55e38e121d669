// The graph's `robot:` section describes the robot once: its lidars (mount and frame id), track,
// wheels and body. A component type that needs one of these values declares, next to its
// parameter table, which key of its own block the value fills; the graph loader then fills that
// key in every such component whose block does not give it. So the lidar mounts are written once
// for the selector, the obstacle detector and the simulated lidars, and a component's own value
// still wins (the simulated lidars' true mounts, a calibrated selector).
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace engrais::composition {

// A value of the robot section ("lidars.front.x", "body.length") and the key of a component's
// block it fills ("lidars.front.x", "fsm.body_length"), both dotted paths.
struct RobotValue {
  std::string robot_key;
  std::string parameter_key;
};

class RobotValueRegistry {
 public:
  static RobotValueRegistry& global();
  bool add(std::string type, std::vector<RobotValue> values);
  // Empty for a type that takes nothing from the robot section.
  const std::vector<RobotValue>& values_of(std::string_view type) const;
  std::vector<std::string> types() const;

 private:
  std::map<std::string, std::vector<RobotValue>, std::less<>> values_;
};

// `robot_key` for each of the lidars `names`, at the same key of the block: the mounts x, y, yaw
// of a component that reads lidars: {front: {x, y, yaw}, back: {...}}.
std::vector<RobotValue> lidar_mounts(const std::vector<std::string>& names);
// The same and each lidar's frame_id, for a component that tells the lidars apart by it.
std::vector<RobotValue> lidar_mounts_and_frames(const std::vector<std::string>& names);

}  // namespace engrais::composition

#define ENGRAIS_ROBOT_VALUES_CONCAT_INNER(a, b) a##b
#define ENGRAIS_ROBOT_VALUES_CONCAT(a, b) ENGRAIS_ROBOT_VALUES_CONCAT_INNER(a, b)

// Registers which values of the graph's robot section a component type takes (a
// std::vector<RobotValue>).
#define ENGRAIS_REGISTER_ROBOT_VALUES(TypeName, ...)                                         \
  namespace {                                                                                \
  [[maybe_unused]] const bool ENGRAIS_ROBOT_VALUES_CONCAT(engrais_robot_values_, __LINE__) = \
      ::engrais::composition::RobotValueRegistry::global().add(TypeName, __VA_ARGS__);       \
  }
