#include "engrais/recording/cdr_codec.hpp"

#include <cstring>

namespace engrais::recording {

CdrCodec::CdrCodec(const composition::TypeSupport& type)
    : type_(&type), dds_type_(type.make_dds_type()) {}

std::string_view CdrCodec::serialize(const void* message) {
  void* data = const_cast<void*>(message);  // Fast DDS's serialize() only reads it
  const std::uint32_t size = dds_type_->getSerializedSizeProvider(data)();
  if (payload_.max_size < size) payload_.reserve(size);
  payload_.length = 0;
  if (!dds_type_->serialize(data, &payload_)) return {};
  return {reinterpret_cast<const char*>(payload_.data), payload_.length};
}

std::shared_ptr<const void> CdrCodec::deserialize(std::string_view bytes) const {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  if (!bytes.empty()) std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  void* data = dds_type_->createData();
  auto type = dds_type_;
  std::shared_ptr<const void> message(
      data, [type](const void* p) { type->deleteData(const_cast<void*>(p)); });
  if (!dds_type_->deserialize(&payload, data)) return nullptr;
  return message;
}

}  // namespace engrais::recording
