// A lidar's mount as the navigation components read it from their `lidars:` block: x, y, yaw
// of the sensor in the robot frame, each defaulting to the struct's.
#pragma once

#include "engrais/composition/parameter_table.hpp"
#include "engrais/geometry/types.hpp"

namespace engrais::components {

inline composition::ParameterTable<geometry::Pose2> mount_table() {
  using composition::Range;
  using geometry::Pose2;
  composition::ParameterTable<Pose2> t;
  t.number("x", &Pose2::x, Range::any(), "m", "the sensor's position in the robot frame");
  t.number("y", &Pose2::y, Range::any(), "m", "the sensor's position in the robot frame");
  t.number("yaw", &Pose2::yaw, Range::any(), "rad", "the sensor's heading in the robot frame");
  return t;
}

inline geometry::Pose2 read_mount(const composition::Parameters& p, geometry::Pose2 pose) {
  static const composition::ParameterTable<geometry::Pose2> table = mount_table();
  table.read(p, pose);
  return pose;
}

}  // namespace engrais::components
