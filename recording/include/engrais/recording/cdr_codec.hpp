#pragma once

#include <fastdds/rtps/common/SerializedPayload.h>

#include <memory>
#include <string_view>

#include "engrais/composition/type_support.hpp"

namespace engrais::recording {

// Serialises a message of any graph type to CDR and back through its Fast DDS type support. The
// bytes start with the 4-byte encapsulation header, exactly as ROS 2 puts them on the wire and in
// bags, so recordings and the live view carry the same bytes as the DDS bridge.
class CdrCodec {
 public:
  explicit CdrCodec(const composition::TypeSupport& type);

  // The view stays valid until the next serialize() on this codec.
  std::string_view serialize(const void* message);
  // nullptr when the bytes do not decode as this type.
  std::shared_ptr<const void> deserialize(std::string_view bytes) const;
  const composition::TypeSupport& type() const { return *type_; }

 private:
  const composition::TypeSupport* type_;
  std::shared_ptr<eprosima::fastdds::dds::TopicDataType> dds_type_;
  eprosima::fastrtps::rtps::SerializedPayload_t payload_;
};

}  // namespace engrais::recording
