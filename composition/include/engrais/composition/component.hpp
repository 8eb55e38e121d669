#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engrais/composition/context.hpp"

namespace engrais::composition {

// A component is built from its Context: the constructor reads parameters and declares topics and
// timers, and must not touch hardware (the host may build a component only to learn its topics).
// start() opens devices; stop() closes them and flushes outputs. A component owns no thread.
class Component {
 public:
  virtual ~Component() = default;
  virtual void start() {}
  virtual void stop() {}
};

class Registry {
 public:
  using Factory = std::function<std::unique_ptr<Component>(Context&)>;

  static Registry& global();

  bool add(std::string type, std::string summary, Factory factory);
  // Throws a GraphError that lists the known types when `type` is unknown.
  std::unique_ptr<Component> create(std::string_view type, Context& context,
                                    std::string_view origin) const;
  bool contains(std::string_view type) const { return entries_.count(std::string(type)) != 0; }
  std::vector<std::pair<std::string, std::string>> list() const;  // (type, summary)

 private:
  struct Entry {
    std::string summary;
    Factory factory;
  };
  std::map<std::string, Entry, std::less<>> entries_;
};

}  // namespace engrais::composition

#define ENGRAIS_COMPOSITION_CONCAT_INNER(a, b) a##b
#define ENGRAIS_COMPOSITION_CONCAT(a, b) ENGRAIS_COMPOSITION_CONCAT_INNER(a, b)

// Registers a component class under a graph-file type name, with a one-line summary for --list.
#define ENGRAIS_REGISTER_COMPONENT(Class, TypeName, Summary)                              \
  namespace {                                                                             \
  [[maybe_unused]] const bool ENGRAIS_COMPOSITION_CONCAT(engrais_registered_, __LINE__) = \
      ::engrais::composition::Registry::global().add(                                     \
          TypeName, Summary,                                                              \
          [](::engrais::composition::Context& context)                                    \
              -> std::unique_ptr<::engrais::composition::Component> {                     \
            return std::make_unique<Class>(context);                                      \
          });                                                                             \
  }
