// The graph's `robot:` section: read and checked here, then its values fill the keys that the
// component types declared (robot_values.hpp) in every component whose block does not give them.
#include <cmath>
#include <set>
#include <utility>

#include "engrais/composition/robot_values.hpp"
#include "graph_parts.hpp"
#include "graph_yaml.hpp"

namespace engrais::composition::graph_parts {

using namespace graph_yaml;

namespace {

void positive_metres(const std::string& file, const YAML::Node& node, const std::string& key) {
  const double v = scalar<double>(file, node, key);
  if (!std::isfinite(v) || !(v > 0)) fail(file, node, key + " must be a positive length in metres");
}

void finite(const std::string& file, const YAML::Node& node, const std::string& key) {
  const double v = scalar<double>(file, node, key);
  if (!std::isfinite(v)) fail(file, node, key + " must be a finite number");
}

// A robot description file: a `robot:` section alone, which graphs include with
// `robot: {include: FILE}` so that the simulation's and the robot's graphs describe one robot.
void include_description(const std::string& file, const YAML::Node& node, RobotSection& into,
                         Chain& chain) {
  const ReferencedFile ref = read_referenced(file, node, "include", chain);
  const YAML::Node root = load_yaml(ref.text, ref.label);
  if (!root || !root.IsMap() || !root["robot"])
    throw GraphError(ref.label + ": a robot description file holds a 'robot:' section");
  only_keys(ref.label, root, {"robot"}, "a robot description file");
  chain.push_back(ref.key);
  parse_robot(ref.label, root["robot"], std::make_shared<const std::string>(ref.text), into, chain);
  chain.pop_back();
}

// The first name of a dotted path, and the rest ("" when it is the last).
std::pair<std::string, std::string> split_first(const std::string& path) {
  const std::size_t dot = path.find('.');
  if (dot == std::string::npos) return {path, ""};
  return {path.substr(0, dot), path.substr(dot + 1)};
}

// The value at a dotted path under `node`, or an invalid node. Recursive, never assigning a
// node variable: yaml-cpp's assignment would rebind the node it refers to inside the document.
YAML::Node find_path(const YAML::Node& node, const std::string& path) {
  if (!node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const auto [key, rest] = split_first(path);
  const YAML::Node value = node[key];
  if (rest.empty() || !value) return value;
  return find_path(value, rest);
}

// Sets the value at a dotted path of a parameter block, making the maps on the way; false when
// the block already has a value there, or something other than a map on the way (the
// component's own value, or a mistake its parameter check reports).
bool fill_path(YAML::Node block, const std::string& path, const YAML::Node& value) {
  const auto [key, rest] = split_first(path);
  const YAML::Node existing = static_cast<const YAML::Node&>(block)[key];
  if (rest.empty()) {
    if (existing) return false;
    block[key] = value;
    return true;
  }
  if (existing && !existing.IsMap()) return false;
  if (!existing) block[key] = YAML::Node(YAML::NodeType::Map);
  return fill_path(block[key], rest, value);
}

}  // namespace

void parse_robot(const std::string& file, const YAML::Node& robot,
                 const std::shared_ptr<const std::string>& text, RobotSection& into, Chain& chain) {
  only_keys(file, robot, {"include", "track", "wheel_radius", "wheel_width", "body", "lidars"},
            "'robot'");
  // The included description first: this section's own values replace its.
  if (const auto include = robot["include"]) include_description(file, include, into, chain);
  const auto given = [&](const std::string& path) { into[path] = RobotLeaf{file, text}; };
  for (const char* key : {"track", "wheel_radius", "wheel_width"}) {
    if (const auto node = robot[key]) {
      positive_metres(file, node, key);
      given(key);
    }
  }
  if (const auto body = robot["body"]) {
    only_keys(file, body, {"length", "width"}, "'robot.body'");
    for (const char* key : {"length", "width"}) {
      if (const auto node = body[key]) {
        positive_metres(file, node, std::string("body.") + key);
        given(std::string("body.") + key);
      }
    }
  }
  if (const auto lidars = robot["lidars"]) {
    if (!lidars.IsMap())
      fail(file, lidars, "robot.lidars must be a map NAME: {x, y, yaw, frame_id}");
    std::set<std::string> seen;
    for (const auto& kv : lidars) {
      const std::string name = key_text(file, kv.first);
      if (name.empty() || name.find('.') != std::string::npos)
        fail(file, kv.first, "a lidar's name must be a plain name without '.'");
      if (!seen.insert(name).second) fail(file, kv.first, "lidar '" + name + "' given twice");
      const std::string where = "lidars." + name;
      only_keys(file, kv.second, {"x", "y", "yaw", "frame_id"}, "'robot." + where + "'");
      for (const char* axis : {"x", "y", "yaw"}) {
        if (const auto node = kv.second[axis]) {
          finite(file, node, where + "." + axis);
          given(where + "." + axis);
        }
      }
      if (const auto frame = kv.second["frame_id"]) {
        if (scalar<std::string>(file, frame, where + ".frame_id").empty())
          fail(file, frame, where + ".frame_id must not be empty");
        given(where + ".frame_id");
      }
    }
  }
}

void fill_robot_values(const RobotSection& robot, GraphSpec& g) {
  if (robot.empty()) return;
  for (auto& c : g.components) {
    const auto& values = RobotValueRegistry::global().values_of(c.type);
    // Each value is a node of its own, read anew from its file: a node shared between two
    // blocks would change in both when one of them is assigned (yaml-cpp's reference semantics),
    // and a copy (YAML::Clone) would lose the position that an error message names.
    std::map<const std::string*, YAML::Node> fresh;
    for (const RobotValue& v : values) {
      const auto leaf = robot.find(v.robot_key);
      if (leaf == robot.end()) continue;
      if (!c.parameters || !c.parameters.IsMap()) c.parameters = YAML::Node(YAML::NodeType::Map);
      auto root = fresh.find(leaf->second.text.get());
      if (root == fresh.end())
        root = fresh.emplace(leaf->second.text.get(), YAML::Load(*leaf->second.text)).first;
      const YAML::Node value = find_path(root->second["robot"], v.robot_key);
      if (value && fill_path(c.parameters, v.parameter_key, value))
        c.parameter_files[v.parameter_key] = leaf->second.file;
    }
  }
}

}  // namespace engrais::composition::graph_parts
