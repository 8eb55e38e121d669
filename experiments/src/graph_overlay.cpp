#include "engrais/experiments/graph_overlay.hpp"

#include <fstream>
#include <sstream>

#include "engrais/composition/error.hpp"

namespace engrais::experiments {

namespace {

[[noreturn]] void fail(const std::string& file, const YAML::Node& node, const std::string& what) {
  std::ostringstream out;
  out << file;
  if (node && !node.Mark().is_null())
    out << ':' << node.Mark().line + 1 << ':' << node.Mark().column + 1;
  throw composition::GraphError(out.str() + ": " + what);
}

std::string key_of(const std::string& file, const YAML::Node& key) {
  if (!key.IsScalar()) fail(file, key, "a key must be a plain name");
  return key.Scalar();
}

// Maps merge key by key; anything else (scalars, lists) replaces what was there.
void merge(YAML::Node into, const YAML::Node& from, const std::string& file) {
  for (const auto& kv : from) {
    const std::string key = key_of(file, kv.first);
    YAML::Node current = into[key];
    if (kv.second.IsMap() && current && current.IsMap())
      merge(current, kv.second, file);
    else
      into[key] = YAML::Clone(kv.second);
  }
}

}  // namespace

void apply_overlay_text(composition::GraphSpec& graph, const std::string& yaml_text,
                        const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw composition::GraphError(file + ":" + std::to_string(e.mark.line + 1) + ":" +
                                  std::to_string(e.mark.column + 1) +
                                  ": YAML syntax error: " + e.msg);
  }
  if (!root || !root.IsMap())
    throw composition::GraphError(file + ": an overlay must be a YAML map with 'components'");
  for (const auto& kv : root) {
    if (key_of(file, kv.first) != "components")
      fail(file, kv.first,
           "unknown key '" + kv.first.Scalar() + "' in an overlay (allowed: components)");
  }
  const YAML::Node components = root["components"];
  if (!components || !components.IsMap())
    fail(file, components ? components : root, "'components' must be a map of component names");
  for (const auto& c : components) {
    const std::string name = key_of(file, c.first);
    composition::ComponentSpec* spec = graph.find_component(name);
    if (!spec) fail(file, c.first, "the graph " + graph.file + " has no component '" + name + "'");
    if (!c.second.IsMap()) fail(file, c.second, "component '" + name + "' must be a map");
    for (const auto& part : c.second) {
      if (key_of(file, part.first) != "parameters")
        fail(file, part.first,
             "unknown key '" + part.first.Scalar() + "' for '" + name + "' (allowed: parameters)");
      if (!part.second.IsMap())
        fail(file, part.second, "parameters of '" + name + "' must be a map");
      if (!spec->parameters || !spec->parameters.IsMap())
        spec->parameters = YAML::Node(YAML::NodeType::Map);
      merge(spec->parameters, part.second, file);
    }
  }
}

void apply_overlay(composition::GraphSpec& graph, const std::filesystem::path& overlay) {
  std::ifstream in(overlay);
  if (!in) throw composition::GraphError(overlay.string() + ": cannot read the overlay");
  std::stringstream text;
  text << in.rdbuf();
  apply_overlay_text(graph, text.str(), overlay.string());
}

}  // namespace engrais::experiments
