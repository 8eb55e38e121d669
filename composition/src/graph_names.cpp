#include "graph_names.hpp"

#include "graph_yaml.hpp"

namespace engrais::composition::graph_names {

using namespace graph_yaml;

namespace {

bool letter(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}
bool digit(char c) {
  return c >= '0' && c <= '9';
}

// The problem of `name`'s segments after its leading '/', if any: "" when there is none.
std::string segments_problem(const std::string& name) {
  const std::size_t start = !name.empty() && name.front() == '/' ? 1 : 0;
  if (name.size() == start) return "is empty";
  if (name.back() == '/') return "ends with '/'";
  if (name.find("//") != std::string::npos) return "has an empty segment ('//')";
  bool segment_start = true;
  for (std::size_t i = start; i < name.size(); ++i) {
    const char c = name[i];
    if (c == '/') {
      segment_start = true;
      continue;
    }
    if (segment_start && digit(c)) return "has a segment starting with a digit";
    segment_start = false;
    if (!letter(c) && !digit(c) && c != '_')
      return std::string("holds '") + c + "' (a name is letters, digits, '_' and '/')";
  }
  return "";
}

}  // namespace

std::string topic_name_problem(const std::string& name) {
  return segments_problem(name);
}

std::string nested_namespace(const std::string& file, const YAML::Node& node,
                             const std::string& outer) {
  const auto name = scalar<std::string>(file, node, "namespace");
  if (name == "/") return "";  // the root, as in ROS 2
  if (const std::string problem = segments_problem(name); !problem.empty())
    fail(file, node, "namespace '" + name + "' " + problem);
  return name.front() == '/' ? name : outer + "/" + name;
}

std::string resolved_topic(const std::string& file, const YAML::Node& node, const std::string& what,
                           const std::string& topic_namespace) {
  const auto name = scalar<std::string>(file, node, what);
  if (const std::string problem = segments_problem(name); !problem.empty())
    fail(file, node, what + " '" + name + "' " + problem);
  return name.front() == '/' ? name : topic_namespace + "/" + name;
}

}  // namespace engrais::composition::graph_names
