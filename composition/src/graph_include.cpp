// `include:` items of a components list: another file's components and topics, placed on a host
// and with parameter values and remaps overridden, so that a block such as the navigation is
// written once and shared by the graphs that run it (the robot's, the simulation's).
#include <set>

#include "graph_names.hpp"
#include "graph_parts.hpp"
#include "graph_yaml.hpp"

namespace engrais::composition::graph_parts {

using namespace graph_yaml;

namespace {

// The included file, read as a graph file that holds only components and topics: its graph
// settings, hosts and security are those of the graph that includes it. Its components are in
// `topic_namespace` (the include's), or in the file's own namespace inside that.
GraphSpec read_included(const ReferencedFile& ref, Chain& chain,
                        const std::string& topic_namespace) {
  const YAML::Node root = load_yaml(ref.text, ref.label);
  if (!root || !root.IsMap()) throw GraphError(ref.label + ": an included file must be a YAML map");
  only_keys(ref.label, root, {"topics", "namespace", "components"},
            "an included file (graph settings, hosts and security are the including graph's)");
  GraphSpec part;
  part.file = ref.label;
  std::set<std::string> own_topics;
  if (const auto topics = root["topics"]) {
    parse_topics(ref.label, topics, part, false);
    for (const auto& [name, topic] : part.topics) own_topics.insert(name);
  }
  if (!root["components"]) throw GraphError(ref.label + ": the included file has no 'components'");
  const std::string own_namespace =
      root["namespace"]
          ? graph_names::nested_namespace(ref.label, root["namespace"], topic_namespace)
          : topic_namespace;
  chain.push_back(ref.key);
  append_components(ref.label, root["components"], part,
                    ListContext{own_topics, chain, true, own_namespace});
  chain.pop_back();
  for (auto& c : part.components) {
    if (c.parameters_file.empty()) c.parameters_file = part.file;
  }
  return part;
}

void place_on_host(const std::string& file, const YAML::Node& node, GraphSpec& part,
                   const GraphSpec& g, bool included) {
  if (included)
    fail(file, node, "an included file names no host; the graph that includes it places it");
  const auto host = scalar<std::string>(file, node, "host");
  const std::set<std::string> hosts(g.hosts.begin(), g.hosts.end());
  if (!hosts.empty() && !hosts.count(host))
    fail(file, node, "include on unknown host '" + host + "' (hosts: " + joined(hosts) + ")");
  for (auto& c : part.components) c.host = host;
}

void override_remaps(const std::string& file, const YAML::Node& remap, GraphSpec& part) {
  if (!remap.IsMap()) fail(file, remap, "remap must be a map component: {port: topic}");
  std::set<std::string> seen;
  for (const auto& kv : remap) {
    const auto name = key_text(file, kv.first);
    if (!seen.insert(name).second)
      fail(file, kv.first, "remaps of component '" + name + "' given twice");
    ComponentSpec* c = part.find_component(name);
    if (!c)
      fail(file, kv.first,
           "remap: " + part.file + " has no component '" + name +
               "' (components: " + component_names(part) + ")");
    parse_remaps(file, kv.second, *c, true);
  }
}

// The included topics join the graph's; the including file's own declaration of one replaces
// the included one (its QoS or observe flag for this graph), any other repeat is a mistake.
void merge_topics(const std::string& file, const YAML::Node& item, const GraphSpec& part,
                  GraphSpec& g, const std::set<std::string>& own_topics) {
  for (const auto& [name, topic] : part.topics) {
    const auto it = g.topics.find(name);
    if (it == g.topics.end()) {
      g.topics.emplace(name, topic);
    } else if (!own_topics.count(name)) {
      fail(file, item,
           "topic '" + name + "' of " + part.file + " (" + topic.origin +
               ") is already declared at " + it->second.origin);
    }
  }
}

}  // namespace

void append_include(const std::string& file, const YAML::Node& item, GraphSpec& g,
                    ListContext context) {
  only_keys(file, item, {"include", "host", "namespace", "parameters", "remap"}, "an include");
  const ReferencedFile ref = read_referenced(file, item["include"], "include", context.chain);
  const std::string topic_namespace =
      item["namespace"]
          ? graph_names::nested_namespace(file, item["namespace"], context.topic_namespace)
          : context.topic_namespace;
  GraphSpec part = read_included(ref, context.chain, topic_namespace);
  if (const auto host = item["host"]) place_on_host(file, host, part, g, context.included);
  if (const auto parameters = item["parameters"])
    override_parameters(file, parameters, part, part.file);
  if (const auto remap = item["remap"]) override_remaps(file, remap, part);
  merge_topics(file, item["include"], part, g, context.own_topics);
  for (auto& c : part.components) {
    if (const ComponentSpec* first = g.find_component(c.name))
      fail(file, item["include"],
           "component '" + c.name + "' of " + part.file + " (" + c.origin +
               ") is already in the graph (" + first->origin + ")");
    g.components.push_back(std::move(c));
  }
}

void override_parameters(const std::string& file, const YAML::Node& parameters, GraphSpec& g,
                         const std::string& whose) {
  if (!parameters.IsMap())
    fail(file, parameters, "parameters must be a map component: {parameter: value}");
  std::set<std::string> seen;
  for (const auto& kv : parameters) {
    const auto name = key_text(file, kv.first);
    if (!seen.insert(name).second)
      fail(file, kv.first, "parameters of component '" + name + "' given twice");
    ComponentSpec* c = g.find_component(name);
    if (!c)
      fail(file, kv.first,
           "parameters: " + whose + " has no component '" + name +
               "' (components: " + component_names(g) + ")");
    if (kv.second.IsNull()) continue;
    if (!kv.second.IsMap()) fail(file, kv.second, "parameters of '" + name + "' must be a map");
    if (!c->parameters || !c->parameters.IsMap()) c->parameters = YAML::Node(YAML::NodeType::Map);
    merge_parameters(file, c->parameters, kv.second, "", c->parameter_files);
  }
}

}  // namespace engrais::composition::graph_parts
