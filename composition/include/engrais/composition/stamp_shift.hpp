// Moving the header stamp of a message known only by its graph type name: the DDS bridge carries
// the stamps of a host whose clock is off into this host's clock.
#pragma once

#include <string_view>

#include "engrais/composition/clock.hpp"

namespace engrais::composition {

using StampShift = void (*)(void* message, Duration by);

// The shift for a type with a std_msgs/Header, nullptr for a type without one.
StampShift stamp_shift_for(std::string_view type_name);

}  // namespace engrais::composition
