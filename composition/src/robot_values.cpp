#include "engrais/composition/robot_values.hpp"

namespace engrais::composition {

RobotValueRegistry& RobotValueRegistry::global() {
  static RobotValueRegistry registry;
  return registry;
}

bool RobotValueRegistry::add(std::string type, std::vector<RobotValue> values) {
  auto& entry = values_[std::move(type)];
  entry.insert(entry.end(), values.begin(), values.end());
  return true;
}

const std::vector<RobotValue>& RobotValueRegistry::values_of(std::string_view type) const {
  static const std::vector<RobotValue> none;
  const auto it = values_.find(type);
  return it == values_.end() ? none : it->second;
}

std::vector<std::string> RobotValueRegistry::types() const {
  std::vector<std::string> out;
  for (const auto& [type, values] : values_) out.push_back(type);
  return out;
}

std::vector<RobotValue> lidar_mounts(const std::vector<std::string>& names) {
  std::vector<RobotValue> out;
  for (const auto& name : names) {
    for (const char* axis : {"x", "y", "yaw"}) {
      const std::string key = "lidars." + name + "." + axis;
      out.push_back({key, key});
    }
  }
  return out;
}

std::vector<RobotValue> lidar_mounts_and_frames(const std::vector<std::string>& names) {
  std::vector<RobotValue> out = lidar_mounts(names);
  for (const auto& name : names) {
    const std::string key = "lidars." + name + ".frame_id";
    out.push_back({key, key});
  }
  return out;
}

}  // namespace engrais::composition
