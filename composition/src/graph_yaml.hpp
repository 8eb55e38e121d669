// The graph loader's YAML reading, shared by its parts (the graph file, its includes, its robot
// section): every mistake is a GraphError "file:line:col: what".
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <set>
#include <string>

#include "engrais/composition/error.hpp"

namespace engrais::composition::graph_yaml {

// "file:line:col" of a node, or "file" when it has no position.
std::string at(const std::string& file, const YAML::Node& node);

[[noreturn]] void fail(const std::string& file, const YAML::Node& node, const std::string& what);

// A map key as text. YAML also allows a list or a map as a key ("? [a, b]"), which yaml-cpp
// would refuse to convert with an exception of its own instead of a located GraphError.
std::string key_text(const std::string& file, const YAML::Node& key);

// `map` must be a map whose keys are all in `allowed`, none given twice.
void only_keys(const std::string& file, const YAML::Node& map, const std::set<std::string>& allowed,
               const std::string& section);

// "a, b, c"
std::string joined(const std::set<std::string>& names);

template <class T>
T scalar(const std::string& file, const YAML::Node& node, const std::string& what) {
  if (!node.IsScalar()) fail(file, node, what + " must be a scalar");
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    fail(file, node, what + ": cannot read '" + node.Scalar() + "'");
  }
}

// Merges parameter values into a component's block: a map merges key by key into a map of the
// block, anything else replaces the block's value. Every value taken is recorded in `files` by
// dotted path with `file`, so that a parameter error points into the file that set it.
void merge_parameters(const std::string& file, YAML::Node base, const YAML::Node& overlay,
                      const std::string& path, std::map<std::string, std::string>& files);

}  // namespace engrais::composition::graph_yaml
