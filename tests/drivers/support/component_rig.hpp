// Builds a registered component on a virtual executor with parameters written as YAML.
#pragma once

#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>

#include "engrais/composition/component.hpp"

namespace engrais::testing {

struct ComponentRig {
  composition::VirtualExecutor executor;
  composition::Bus bus{executor};
  std::shared_ptr<composition::MemorySink> log = std::make_shared<composition::MemorySink>();
  std::vector<std::unique_ptr<composition::Context>> contexts;

  composition::Context& context(const std::string& name, const std::string& yaml_parameters = "{}",
                                std::map<std::string, std::string> remaps = {}) {
    composition::Context::Config c;
    c.name = name;
    c.type = "test";
    c.origin = "test.yaml:1";
    c.parameters = composition::Parameters(YAML::Load(yaml_parameters), "test.yaml",
                                           "component '" + name + "'");
    c.remaps = std::move(remaps);
    c.log_sink = log;
    contexts.push_back(std::make_unique<composition::Context>(std::move(c), bus));
    return *contexts.back();
  }

  std::unique_ptr<composition::Component> make(const std::string& type, const std::string& name,
                                               const std::string& yaml_parameters,
                                               std::map<std::string, std::string> remaps = {}) {
    auto& ctx = context(name, yaml_parameters, std::move(remaps));
    auto component = composition::Registry::global().create(type, ctx, "test.yaml:1");
    ctx.parameters().check_all_used();
    return component;
  }

  composition::Time now() const { return executor.clock().now(); }
  void run_for(std::chrono::nanoseconds d) { executor.run_until(now() + d); }
};

}  // namespace engrais::testing
