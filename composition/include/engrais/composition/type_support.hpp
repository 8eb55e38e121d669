#pragma once

#include <fastdds/dds/topic/TopicDataType.hpp>

#include <memory>
#include <string_view>

#include "engrais/composition/clock.hpp"
#include "engrais/msgs/message_traits.hpp"

namespace engrais::composition {

// What the composition layer needs to know of a message type without knowing the type: its graph
// name ("sensor_msgs/msg/LaserScan"), for topics that cross a process boundary a factory of its
// Fast DDS type support, and for a type with a std_msgs/Header a function that moves the header
// stamp (the DDS bridge carries stamps of a host whose clock is off into this host's clock). One
// instance per type, compared by address. Made where a component names the type (publisher<T>,
// subscribe<T>), so the composition layer itself includes no message type but the clock's Time.
struct TypeSupport {
  using StampShift = void (*)(void* message, Duration by);

  std::string_view name;
  eprosima::fastdds::dds::TopicDataType* (*make_dds_type)();
  StampShift shift_stamp;  // nullptr for a type without a header
};

template <class T>
const TypeSupport& type_support_for() {
  constexpr TypeSupport::StampShift shift = [] {
    if constexpr (requires(T & m) { m.header().stamp(); }) {
      return +[](void* message, Duration by) {
        auto& header = static_cast<T*>(message)->header();
        header.stamp(to_stamp(from_stamp(header.stamp()) + by));
      };
    } else {
      return TypeSupport::StampShift{nullptr};
    }
  }();
  static const TypeSupport support{msgs::MessageTraits<T>::name,
                                   []() -> eprosima::fastdds::dds::TopicDataType* {
                                     return new typename msgs::MessageTraits<T>::PubSubType();
                                   },
                                   shift};
  return support;
}

}  // namespace engrais::composition
