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
  // One entry per struct of idl/*.idl, written at build time from the IDL files (see
  // idl/cmake/ros2_definitions.cmake), so that a schema cannot drift from its type.
  static const std::map<std::string_view, Definition> table = {
#include "engrais/msgs/ros2_definitions.inc"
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
