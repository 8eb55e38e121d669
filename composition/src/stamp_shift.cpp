#include "engrais/composition/stamp_shift.hpp"

#include "engrais/msgs/messages.hpp"

namespace engrais::composition {

namespace {

template <class T>
void shift_header_stamp(void* message, Duration by) {
  auto& header = static_cast<T*>(message)->header();
  header.stamp(to_stamp(from_stamp(header.stamp()) + by));
}

template <class... T>
StampShift find(std::string_view type_name) {
  StampShift shift = nullptr;
  const auto try_one = [&]<class M>() {
    if constexpr (requires(M & m) { m.header().stamp(); }) {
      if (type_name == msgs::MessageTraits<M>::name) shift = &shift_header_stamp<M>;
    }
  };
  (try_one.template operator()<T>(), ...);
  return shift;
}

}  // namespace

StampShift stamp_shift_for(std::string_view type_name) {
  using namespace engrais_msgs::msg;
  return find<sensor_msgs::msg::LaserScan, PointSet, LineSet, WheelCommand, Heartbeat, DriveMode,
              TeleopCommand, WheelStatus, NavState, RowSelection, ControlInputs, LaneShift,
              Pose2DStamped, TruePose, SimWorld, Count>(type_name);
}

}  // namespace engrais::composition
