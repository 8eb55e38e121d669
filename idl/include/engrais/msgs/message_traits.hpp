// What the graph knows of a message type: its ROS 2 style name ("pkg/msg/Type", as graph files
// write it) and the Fast DDS type support generated for it. The specialisations are generated per
// IDL file, in engrais/msgs/<file>.hpp (idl/cmake/message_traits.cmake): a component includes the
// headers of the types it uses.
#pragma once

#include <string_view>

namespace engrais::msgs {

// An unspecialised use fails to compile: the type was never declared in idl/, or the header of
// its IDL file is not included.
template <class T>
struct MessageTraits;

}  // namespace engrais::msgs

#define ENGRAIS_MESSAGE_TRAITS(CppType, GraphName)      \
  template <>                                           \
  struct MessageTraits<CppType> {                       \
    using PubSubType = CppType##PubSubType;             \
    static constexpr std::string_view name = GraphName; \
  }
