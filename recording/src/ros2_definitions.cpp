#include "engrais/recording/ros2_definitions.hpp"

#include <map>
#include <set>
#include <stdexcept>
#include <vector>

namespace engrais::recording {

namespace {

struct Definition {
  const char* text;
  std::vector<std::string_view> uses;  // message types named in the text
};

const std::map<std::string_view, Definition>& definitions() {
  static const std::map<std::string_view, Definition> table = {
      {"builtin_interfaces/msg/Time", {"int32 sec\nuint32 nanosec\n", {}}},
      {"std_msgs/msg/Header",
       {"builtin_interfaces/Time stamp\nstring frame_id\n", {"builtin_interfaces/msg/Time"}}},
      {"sensor_msgs/msg/LaserScan",
       {"std_msgs/Header header\nfloat32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\n"
        "float32 time_increment\nfloat32 scan_time\nfloat32 range_min\nfloat32 range_max\n"
        "float32[] ranges\nfloat32[] intensities\n",
        {"std_msgs/msg/Header"}}},
      {"geometry_msgs/msg/Pose2D", {"float64 x\nfloat64 y\nfloat64 theta\n", {}}},
      {"engrais_msgs/msg/Point2D", {"float64 x\nfloat64 y\nfloat64 weight\n", {}}},
      {"engrais_msgs/msg/PointSet",
       {"std_msgs/Header header\nengrais_msgs/Point2D[] points\n",
        {"std_msgs/msg/Header", "engrais_msgs/msg/Point2D"}}},
      {"engrais_msgs/msg/LineModel",
       {"float64 slope\nfloat64 intercept\nfloat64 x_min\nfloat64 x_max\nuint32 support\n"
        "float64 energy\nbool predicted\n",
        {}}},
      {"engrais_msgs/msg/LineSet",
       {"std_msgs/Header header\nengrais_msgs/LineModel[] lines\nstring algorithm\n"
        "float64 compute_time\nuint32 input_points\n",
        {"std_msgs/msg/Header", "engrais_msgs/msg/LineModel"}}},
      {"engrais_msgs/msg/WheelCommand",
       {"std_msgs/Header header\nfloat64 left\nfloat64 right\n", {"std_msgs/msg/Header"}}},
      {"engrais_msgs/msg/Heartbeat",
       {"std_msgs/Header header\nbool emergency\nstring sender\nuint32 sequence_number\n",
        {"std_msgs/msg/Header"}}},
      {"engrais_msgs/msg/DriveMode",
       {"uint8 MANUAL=0\nuint8 AUTOMATIC=1\nstd_msgs/Header header\nuint8 mode\n",
        {"std_msgs/msg/Header"}}},
      {"engrais_msgs/msg/TeleopCommand",
       {"std_msgs/Header header\nfloat64 linear\nfloat64 angular\nbool deadman\nbool emergency\n",
        {"std_msgs/msg/Header"}}},
      {"engrais_msgs/msg/WheelStatus",
       {"std_msgs/Header header\nstring wheel\nfloat64 speed\nfloat64 battery_voltage\n"
        "float64 battery_percent\nuint32 status_bits\n",
        {"std_msgs/msg/Header"}}},
      {"engrais_msgs/msg/NavState",
       {"uint8 INITIAL=0\nuint8 ENTRY_TURN=1\nuint8 ENTRY_DRIVE=2\nuint8 ENTRY_BACK=3\n"
        "uint8 FORWARD=4\nuint8 BACKWARD=5\nuint8 LINEAR_STOP=6\nuint8 ANGULAR_STOP=7\n"
        "uint8 LEFT_TURN_BEGIN=8\nuint8 LEFT_TURN_MID=9\nuint8 LEFT_TURN_MERGE=10\n"
        "uint8 RIGHT_TURN_BEGIN=11\nuint8 RIGHT_TURN_MID=12\nuint8 RIGHT_TURN_MERGE=13\n"
        "uint8 END=14\nuint8 LOST=15\n"
        "std_msgs/Header header\nuint8 state\nuint32 lane_index\nfloat64 ratio\nfloat64 angle\n"
        "float64 row_spacing\nstring reason\nengrais_msgs/LineModel[] selected\n",
        {"std_msgs/msg/Header", "engrais_msgs/msg/LineModel"}}},
      {"engrais_msgs/msg/SelectedLine",
       {"engrais_msgs/LineModel line\nbool found\n", {"engrais_msgs/msg/LineModel"}}},
      {"engrais_msgs/msg/RowSelection",
       {"uint8 INITIALISING=0\nuint8 TRACKING=1\nuint8 LOST=2\n"
        "std_msgs/Header header\nengrais_msgs/SelectedLine[] lines\nfloat64 row_spacing\n"
        "uint8 status\nuint32 found_count\nuint32 init_samples\nuint32 missed_cycles\n"
        "int32 lane_shifts\nfloat64 lidar_silence\nengrais_msgs/Point2D[] points\n"
        "engrais_msgs/LaneEstimate estimate\nstring note\nuint32 rejected_inputs\n"
        "float64 init_heading\n",
        {"std_msgs/msg/Header", "engrais_msgs/msg/SelectedLine", "engrais_msgs/msg/Point2D",
         "engrais_msgs/msg/LaneEstimate"}}},
      {"engrais_msgs/msg/LaneEstimate",
       {"bool valid\nfloat64 centre\nfloat64 angle\nfloat64 centre_sigma\nfloat64 angle_sigma\n"
        "float64 along\nfloat64 unobserved\n",
        {}}},
      {"engrais_msgs/msg/ControlInputs",
       {"std_msgs/Header header\nfloat64 ratio\nfloat64 angle\n", {"std_msgs/msg/Header"}}},
      {"engrais_msgs/msg/LaneShift",
       {"std_msgs/Header header\nint32 lanes\n", {"std_msgs/msg/Header"}}},
      {"engrais_msgs/msg/Pose2DStamped",
       {"std_msgs/Header header\ngeometry_msgs/Pose2D pose\n",
        {"std_msgs/msg/Header", "geometry_msgs/msg/Pose2D"}}},
      {"engrais_msgs/msg/SimWorld",
       {"std_msgs/Header header\nstring field\nstring fields_dir\nstring profile\n"
        "float64 wheel_radius\nfloat64 wheel_width\nfloat64 track\nfloat64 body_length\n"
        "float64 body_width\n",
        {"std_msgs/msg/Header"}}},
      {"engrais_msgs/msg/TruePose",
       {"std_msgs/Header header\ngeometry_msgs/Pose2D pose\nfloat64 time\n",
        {"std_msgs/msg/Header", "geometry_msgs/msg/Pose2D"}}},
      {"engrais_msgs/msg/MountCheck",
       {"std_msgs/Header header\nbool valid\nfloat64 angle\nfloat64 offset\n"
        "float64 angle_threshold\nfloat64 offset_threshold\nbool exceeded\nfloat64 observed\n"
        "uint32 pairs\n",
        {"std_msgs/msg/Header"}}},
      {"engrais_msgs/msg/CorridorCheck",
       {"std_msgs/Header header\nint32 direction\nbool blocked\nstring what\nfloat64 distance\n"
        "float64 width\nfloat64 lateral\nuint32 blobs\n",
        {"std_msgs/msg/Header"}}},
      {"diagnostic_msgs/msg/KeyValue", {"string key\nstring value\n", {}}},
      {"diagnostic_msgs/msg/DiagnosticStatus",
       {"byte OK=0\nbyte WARN=1\nbyte ERROR=2\nbyte STALE=3\nbyte level\nstring name\n"
        "string message\nstring hardware_id\ndiagnostic_msgs/KeyValue[] values\n",
        {"diagnostic_msgs/msg/KeyValue"}}},
      {"diagnostic_msgs/msg/DiagnosticArray",
       {"std_msgs/Header header\ndiagnostic_msgs/DiagnosticStatus[] status\n",
        {"std_msgs/msg/Header", "diagnostic_msgs/msg/DiagnosticStatus"}}},
      {"engrais_msgs/msg/Count",
       {"std_msgs/Header header\nuint64 value\n", {"std_msgs/msg/Header"}}},
  };
  return table;
}

const Definition& find(std::string_view type_name) {
  auto it = definitions().find(type_name);
  if (it == definitions().end())
    throw std::invalid_argument("no ROS 2 message definition for type '" + std::string(type_name) +
                                "'");
  return it->second;
}

// "pkg/msg/Type" -> "pkg/Type", as the MSG: separator lines name them.
std::string short_name(std::string_view type_name) {
  const auto first = type_name.find('/');
  const auto last = type_name.rfind('/');
  return std::string(type_name.substr(0, first)) + std::string(type_name.substr(last));
}

void collect(std::string_view type_name, std::vector<std::string_view>& order,
             std::set<std::string_view>& seen) {
  for (std::string_view used : find(type_name).uses) {
    if (!seen.insert(used).second) continue;
    order.push_back(used);
    collect(used, order, seen);
  }
}

}  // namespace

std::string ros2_message_definition(std::string_view type_name) {
  std::string text = find(type_name).text;
  std::vector<std::string_view> order;
  std::set<std::string_view> seen{type_name};
  collect(type_name, order, seen);
  for (std::string_view used : order) {
    text += std::string(80, '=') + "\nMSG: " + short_name(used) + "\n" + find(used).text;
  }
  return text;
}

}  // namespace engrais::recording
