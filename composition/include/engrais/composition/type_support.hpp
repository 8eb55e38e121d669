#pragma once

#include <memory>
#include <string_view>

#include "engrais/msgs/messages.hpp"

namespace engrais::composition {

// What the composition layer needs to know of a message type without knowing the type: its graph
// name ("sensor_msgs/msg/LaserScan") and, for topics that cross a process boundary, a factory of
// its Fast DDS type support. One instance per type, compared by address.
struct TypeSupport {
  std::string_view name;
  eprosima::fastdds::dds::TopicDataType* (*make_dds_type)();
};

template <class T>
const TypeSupport& type_support_for() {
  static const TypeSupport support{msgs::MessageTraits<T>::name,
                                   []() -> eprosima::fastdds::dds::TopicDataType* {
                                     return new typename msgs::MessageTraits<T>::PubSubType();
                                   }};
  return support;
}

}  // namespace engrais::composition
