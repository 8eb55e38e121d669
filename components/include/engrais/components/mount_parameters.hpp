// A lidar's mount as the navigation components read it from their `lidars:` block: x, y, yaw
// of the sensor in the robot frame, each defaulting to the struct's, and for the components
// that tell the lidars apart by their messages' frame ids, that frame id.
#pragma once

#include <string>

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

// A lidar of the robot: where it is mounted and the frame id of its messages' headers.
struct LidarMount {
  geometry::Pose2 pose;
  std::string frame_id;
};

inline composition::ParameterTable<LidarMount> lidar_mount_table() {
  using composition::Range;
  composition::ParameterTable<LidarMount> t;
  t.number(
      "x", [](LidarMount& m) -> double& { return m.pose.x; }, Range::any(), "m",
      "the sensor's position in the robot frame");
  t.number(
      "y", [](LidarMount& m) -> double& { return m.pose.y; }, Range::any(), "m",
      "the sensor's position in the robot frame");
  t.number(
      "yaw", [](LidarMount& m) -> double& { return m.pose.yaw; }, Range::any(), "rad",
      "the sensor's heading in the robot frame");
  t.text("frame_id", &LidarMount::frame_id,
         "the header.frame_id of its data: what arrives in this frame is placed at this mount");
  t.rule(
      "frame_id", [](const LidarMount& m) { return !m.frame_id.empty(); }, "must not be empty");
  return t;
}

// The `lidars:` block of a settings struct with `front` and `back` LidarMount members: both
// mounts, whose frame ids must differ (a message is placed by its frame id).
template <class Settings>
composition::ParameterTable<Settings> lidar_pair_table() {
  composition::ParameterTable<Settings> t;
  t.template block<LidarMount>("front", &Settings::front, lidar_mount_table(), "the front lidar");
  t.template block<LidarMount>("back", &Settings::back, lidar_mount_table(), "the back lidar");
  t.rule(
      "back", [](const Settings& s) { return s.back.frame_id != s.front.frame_id; },
      "frame_id must differ from the front lidar's");
  return t;
}

inline geometry::Pose2 read_mount(const composition::Parameters& p, geometry::Pose2 pose) {
  static const composition::ParameterTable<geometry::Pose2> table = mount_table();
  table.read(p, pose);
  return pose;
}

}  // namespace engrais::components
