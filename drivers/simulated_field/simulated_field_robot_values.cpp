// The simulated robot is the graph's robot section (robot_values.hpp): the lidars' nominal mounts
// and frame ids, the wheels and the body, unless the field's own block gives them (the true mounts
// of a lidar that the navigation believes elsewhere). The profile's defaults are the same robot.
#include "engrais/composition/robot_values.hpp"
#include "engrais/drivers/simulation_type_names.hpp"

namespace {

std::vector<engrais::composition::RobotValue> simulated_robot() {
  std::vector<engrais::composition::RobotValue> values =
      engrais::composition::lidar_mounts({"front", "back"});
  for (const char* lidar : {"front", "back"}) {
    const std::string key = std::string("lidars.") + lidar + ".frame_id";
    values.push_back({key, key});
  }
  values.push_back({"track", "robot.track"});
  values.push_back({"wheel_radius", "robot.wheel_radius"});
  values.push_back({"wheel_width", "robot.wheel_width"});
  values.push_back({"body.length", "robot.body_length"});
  values.push_back({"body.width", "robot.body_width"});
  return values;
}

}  // namespace

ENGRAIS_REGISTER_ROBOT_VALUES(engrais::drivers::type_names::kSimulatedField, simulated_robot())
