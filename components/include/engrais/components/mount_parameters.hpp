// A lidar's mount as the navigation components read it from their `lidars:` block: x, y, yaw
// of the sensor in the robot frame, each defaulting to `pose`'s.
#pragma once

#include "engrais/composition/parameters.hpp"
#include "engrais/geometry/types.hpp"

namespace engrais::components {

inline geometry::Pose2 read_mount(const composition::Parameters& p, geometry::Pose2 pose) {
  return {p.get<double>("x", pose.x), p.get<double>("y", pose.y), p.get<double>("yaw", pose.yaw)};
}

}  // namespace engrais::components
