#include "engrais/composition/component.hpp"
#include "engrais/composition/error.hpp"

namespace engrais::composition {

Registry& Registry::global() {
  static Registry registry;
  return registry;
}

bool Registry::add(std::string type, std::string summary, Factory factory) {
  entries_[std::move(type)] = Entry{std::move(summary), std::move(factory)};
  return true;
}

std::unique_ptr<Component> Registry::create(std::string_view type, Context& context,
                                            std::string_view origin) const {
  auto it = entries_.find(type);
  if (it == entries_.end()) {
    std::string known;
    for (const auto& [name, entry] : entries_) known += "\n  " + name;
    throw GraphError(std::string(origin) + ": unknown component type '" + std::string(type) +
                     "'; known types:" + (known.empty() ? std::string(" (none)") : known));
  }
  return it->second.factory(context);
}

std::vector<std::pair<std::string, std::string>> Registry::list() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [name, entry] : entries_) out.emplace_back(name, entry.summary);
  return out;
}

}  // namespace engrais::composition
