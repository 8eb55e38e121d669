#pragma once

#include <string>
#include <string_view>

namespace engrais::recording {

// The ROS 2 .msg text of a message type ("sensor_msgs/msg/LaserScan"), followed by the text of
// every type it uses, each after a line of 80 '=' and "MSG: pkg/Type", as rosbag2 and the ROS 2
// Foxglove bridge write them ("ros2msg" schema encoding). The layouts mirror idl/*.idl field for
// field (tests/recording/ros2_definitions_test.cpp compares them with idl/ field by field).
// Throws std::invalid_argument for a type that idl/ does not declare.
std::string ros2_message_definition(std::string_view type_name);

}  // namespace engrais::recording
