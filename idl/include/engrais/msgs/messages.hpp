// Every Engrais message type, with the ROS 2 style name used in graph files ("pkg/msg/Type") and
// the Fast DDS type support generated for it.
#pragma once

#include <string_view>

#include "builtin_interfaces.h"
#include "builtin_interfacesPubSubTypes.h"
#include "diagnostic_msgs.h"
#include "diagnostic_msgsPubSubTypes.h"
#include "engrais_msgs.h"
#include "engrais_msgsPubSubTypes.h"
#include "geometry_msgs.h"
#include "geometry_msgsPubSubTypes.h"
#include "sensor_msgs.h"
#include "sensor_msgsPubSubTypes.h"
#include "std_msgs.h"
#include "std_msgsPubSubTypes.h"

namespace engrais::msgs {

// Specialised once per message type below; an unspecialised use fails to compile, which is how a
// component learns that a type it publishes was never declared in idl/.
template <class T>
struct MessageTraits;

#define ENGRAIS_MESSAGE_TRAITS(CppType, GraphName)      \
  template <>                                           \
  struct MessageTraits<CppType> {                       \
    using PubSubType = CppType##PubSubType;             \
    static constexpr std::string_view name = GraphName; \
  }

ENGRAIS_MESSAGE_TRAITS(builtin_interfaces::msg::Time, "builtin_interfaces/msg/Time");
ENGRAIS_MESSAGE_TRAITS(std_msgs::msg::Header, "std_msgs/msg/Header");
ENGRAIS_MESSAGE_TRAITS(sensor_msgs::msg::LaserScan, "sensor_msgs/msg/LaserScan");
ENGRAIS_MESSAGE_TRAITS(geometry_msgs::msg::Pose2D, "geometry_msgs/msg/Pose2D");
ENGRAIS_MESSAGE_TRAITS(engrais_msgs::msg::PointSet, "engrais_msgs/msg/PointSet");
ENGRAIS_MESSAGE_TRAITS(engrais_msgs::msg::LineSet, "engrais_msgs/msg/LineSet");
ENGRAIS_MESSAGE_TRAITS(engrais_msgs::msg::WheelCommand, "engrais_msgs/msg/WheelCommand");
ENGRAIS_MESSAGE_TRAITS(engrais_msgs::msg::Heartbeat, "engrais_msgs/msg/Heartbeat");
ENGRAIS_MESSAGE_TRAITS(engrais_msgs::msg::DriveMode, "engrais_msgs/msg/DriveMode");
ENGRAIS_MESSAGE_TRAITS(engrais_msgs::msg::TeleopCommand, "engrais_msgs/msg/TeleopCommand");
ENGRAIS_MESSAGE_TRAITS(engrais_msgs::msg::WheelStatus, "engrais_msgs/msg/WheelStatus");
ENGRAIS_MESSAGE_TRAITS(engrais_msgs::msg::NavState, "engrais_msgs/msg/NavState");
ENGRAIS_MESSAGE_TRAITS(engrais_msgs::msg::RowSelection, "engrais_msgs/msg/RowSelection");
ENGRAIS_MESSAGE_TRAITS(engrais_msgs::msg::ControlInputs, "engrais_msgs/msg/ControlInputs");
ENGRAIS_MESSAGE_TRAITS(engrais_msgs::msg::LaneShift, "engrais_msgs/msg/LaneShift");
ENGRAIS_MESSAGE_TRAITS(engrais_msgs::msg::Pose2DStamped, "engrais_msgs/msg/Pose2DStamped");
ENGRAIS_MESSAGE_TRAITS(engrais_msgs::msg::SimWorld, "engrais_msgs/msg/SimWorld");
ENGRAIS_MESSAGE_TRAITS(engrais_msgs::msg::TruePose, "engrais_msgs/msg/TruePose");
ENGRAIS_MESSAGE_TRAITS(engrais_msgs::msg::MountCheck, "engrais_msgs/msg/MountCheck");
ENGRAIS_MESSAGE_TRAITS(engrais_msgs::msg::Count, "engrais_msgs/msg/Count");
ENGRAIS_MESSAGE_TRAITS(engrais_msgs::msg::CorridorCheck, "engrais_msgs/msg/CorridorCheck");
ENGRAIS_MESSAGE_TRAITS(diagnostic_msgs::msg::DiagnosticArray,
                       "diagnostic_msgs/msg/DiagnosticArray");

#undef ENGRAIS_MESSAGE_TRAITS

inline constexpr std::uint8_t kDriveModeManual = 0;
inline constexpr std::uint8_t kDriveModeAutomatic = 1;

// diagnostic_msgs/DiagnosticStatus levels.
inline constexpr std::uint8_t kDiagnosticOk = 0;
inline constexpr std::uint8_t kDiagnosticWarn = 1;
inline constexpr std::uint8_t kDiagnosticError = 2;
inline constexpr std::uint8_t kDiagnosticStale = 3;

}  // namespace engrais::msgs
