// The topic a component's port reaches, one rule for the graph loader and for the running
// component: its remap; a port written as an absolute name is that topic; otherwise the port
// inside the component's namespace ("" for the root).
#pragma once

#include <map>
#include <string>

namespace engrais::composition {

inline std::string port_topic(const std::map<std::string, std::string>& remaps,
                              const std::string& topic_namespace, const std::string& port) {
  if (const auto it = remaps.find(port); it != remaps.end()) return it->second;
  if (!port.empty() && port.front() == '/') return port;
  return topic_namespace + "/" + port;
}

}  // namespace engrais::composition
