#include "graph_yaml.hpp"

#include <sstream>

namespace engrais::composition::graph_yaml {

std::string at(const std::string& file, const YAML::Node& node) {
  std::ostringstream out;
  out << file;
  if (node && !node.Mark().is_null())
    out << ':' << node.Mark().line + 1 << ':' << node.Mark().column + 1;
  return out.str();
}

void fail(const std::string& file, const YAML::Node& node, const std::string& what) {
  throw GraphError(at(file, node) + ": " + what);
}

std::string key_text(const std::string& file, const YAML::Node& key) {
  if (!key.IsScalar()) fail(file, key, "a key must be a plain name, not a list, a map or null");
  return key.Scalar();
}

std::string joined(const std::set<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

void only_keys(const std::string& file, const YAML::Node& map, const std::set<std::string>& allowed,
               const std::string& section) {
  if (!map.IsMap()) fail(file, map, section + " must be a map");
  std::set<std::string> seen;
  for (const auto& kv : map) {
    const auto key = key_text(file, kv.first);
    // yaml-cpp keeps both entries of a repeated key and node[key] returns the first one only.
    if (!seen.insert(key).second)
      fail(file, kv.first, "key '" + key + "' given twice in " + section);
    if (!allowed.count(key))
      fail(file, kv.first,
           "unknown key '" + key + "' in " + section + " (allowed: " + joined(allowed) + ")");
  }
}

void merge_parameters(const std::string& file, YAML::Node base, const YAML::Node& overlay,
                      const std::string& path, std::map<std::string, std::string>& files) {
  std::set<std::string> seen;
  for (const auto& kv : overlay) {
    const auto key = key_text(file, kv.first);
    if (!seen.insert(key).second) fail(file, kv.first, "parameter '" + key + "' given twice");
    const std::string at_path = path.empty() ? key : path + "." + key;
    // Looked up through a const node: yaml-cpp's non-const operator[] would add the key.
    const YAML::Node existing = static_cast<const YAML::Node&>(base)[key];
    if (kv.second.IsMap() && existing && existing.IsMap()) {
      merge_parameters(file, existing, kv.second, at_path, files);
    } else {
      base[key] = kv.second;
      files[at_path] = file;
    }
  }
}

}  // namespace engrais::composition::graph_yaml
