// Objects a front end hands, by type, to the components of a graph it runs in its own process:
// engrais-sim gives the simulation's referee a record to fill and reads it after the run, with
// no lookup of a component by name or type and no cast. A graph run by engrais-host has none,
// and a component that finds no service works alone (here: it writes its files).
#pragma once

#include <map>
#include <memory>
#include <typeindex>
#include <typeinfo>

namespace engrais::composition {

class Services {
 public:
  template <class T>
  void provide(std::shared_ptr<T> service) {
    services_[std::type_index(typeid(T))] = std::move(service);
  }
  // The service of exactly this type, or nullptr.
  template <class T>
  std::shared_ptr<T> find() const {
    const auto it = services_.find(std::type_index(typeid(T)));
    return it == services_.end() ? nullptr : std::static_pointer_cast<T>(it->second);
  }

 private:
  std::map<std::type_index, std::shared_ptr<void>> services_;
};

}  // namespace engrais::composition
