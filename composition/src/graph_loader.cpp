#include <arpa/inet.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include "engrais/composition/error.hpp"
#include "engrais/composition/graph.hpp"
#include "engrais/composition/port_topic.hpp"
#include "graph_names.hpp"
#include "graph_parts.hpp"
#include "graph_yaml.hpp"

namespace engrais::composition {

using namespace graph_yaml;

namespace {

constexpr int kMaxTopicDepth = 100000;

// YAML is Unicode text, but yaml-cpp passes any byte through: a name holding a stray byte could
// not be written back, logged or used as a DDS name faithfully. Overlong forms, surrogates and
// code points above U+10FFFF are not UTF-8 either.
void require_utf8(const std::string& text, const std::string& file) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < text.size();) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[i + k]); };
    const unsigned char c = byte(0);
    const std::size_t n = c < 0x80           ? 1
                          : (c >> 5) == 0x6  ? 2
                          : (c >> 4) == 0xE  ? 3
                          : (c >> 3) == 0x1E ? 4
                                             : 0;
    bool ok = n > 0 && i + n <= text.size();
    std::uint32_t code = n == 1 ? c : n == 2 ? c & 0x1Fu : n == 3 ? c & 0x0Fu : c & 0x07u;
    for (std::size_t k = 1; ok && k < n; ++k) {
      ok = (byte(k) & 0xC0) == 0x80;
      code = code << 6 | (byte(k) & 0x3Fu);
    }
    constexpr std::uint32_t kLeast[] = {0, 0, 0x80, 0x800, 0x10000};
    ok = ok && code >= kLeast[n] && code <= 0x10FFFF && (code < 0xD800 || code > 0xDFFF);
    // Nor does YAML allow control characters other than tab and line breaks; a NUL inside a
    // name is cut off where the name is written back.
    const bool control =
        ok && (code < 0x20 || code == 0x7F) && code != '\t' && code != '\n' && code != '\r';
    if (!ok || control) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", c);
      throw GraphError(file + ":" + std::to_string(line) + ":" + std::to_string(column) +
                       (control ? ": a control character (byte " : ": not UTF-8 text (byte ") +
                       hex + ")");
    }
    if (c == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
    i += n;
  }
}

TopicSpec parse_topic(const std::string& file, const std::string& name, const YAML::Node& node) {
  TopicSpec t;
  t.name = name;
  t.origin = at(file, node);
  if (name.empty() || name.front() != '/')
    fail(file, node, "topic '" + name + "' must start with '/'");
  if (const std::string problem = graph_names::topic_name_problem(name); !problem.empty())
    fail(file, node, "topic '" + name + "' " + problem);
  if (node.IsNull()) return t;
  only_keys(file, node, {"type", "reliability", "durability", "depth", "observe", "external"},
            "topic '" + name + "'");
  if (node["type"]) t.type = scalar<std::string>(file, node["type"], "type");
  if (node["observe"]) t.observe = scalar<bool>(file, node["observe"], "observe");
  if (node["external"]) t.external = scalar<bool>(file, node["external"], "external");
  if (node["reliability"]) {
    const auto r = scalar<std::string>(file, node["reliability"], "reliability");
    if (r != "reliable" && r != "best_effort") {
      fail(file, node["reliability"],
           "reliability must be 'reliable' or 'best_effort', got '" + r + "'");
    }
    t.qos.reliable = r == "reliable";
  }
  if (node["durability"]) {
    const auto d = scalar<std::string>(file, node["durability"], "durability");
    if (d != "volatile" && d != "transient_local") {
      fail(file, node["durability"],
           "durability must be 'volatile' or 'transient_local', got '" + d + "'");
    }
    t.qos.transient_local = d == "transient_local";
  }
  if (node["depth"]) {
    t.qos.depth = scalar<int>(file, node["depth"], "depth");
    // A deeper history is a typo rather than a need (the deepest shipped topic keeps 1000), and a
    // full one holds that many messages in memory per reader.
    if (t.qos.depth < 1) fail(file, node["depth"], "depth must be at least 1");
    if (t.qos.depth > kMaxTopicDepth)
      fail(file, node["depth"], "depth must be at most " + std::to_string(kMaxTopicDepth));
  }
  return t;
}

void parse_graph_section(const std::string& file, const YAML::Node& graph, GraphSpec& g) {
  only_keys(file, graph,
            {"name", "seed", "clock", "duration", "domain_id", "discovery_server",
             "discovery_peers", "loopback_only"},
            "'graph'");
  if (graph["name"]) g.name = scalar<std::string>(file, graph["name"], "name");
  if (graph["seed"]) g.seed = scalar<std::uint64_t>(file, graph["seed"], "seed");
  if (graph["clock"]) {
    const auto c = scalar<std::string>(file, graph["clock"], "clock");
    if (c != "virtual" && c != "steady")
      fail(file, graph["clock"], "clock must be 'virtual' or 'steady', got '" + c + "'");
    g.clock = c == "virtual" ? ClockKind::kVirtual : ClockKind::kSteady;
  }
  if (graph["duration"]) {
    const double d = scalar<double>(file, graph["duration"], "duration");
    if (!(d > 0)) fail(file, graph["duration"], "duration must be a positive number of seconds");
    try {
      g.duration = from_seconds(d);
    } catch (const std::out_of_range& e) {
      fail(file, graph["duration"], std::string("duration: ") + e.what());
    }
  }
  if (graph["domain_id"]) {
    g.domain_id = scalar<int>(file, graph["domain_id"], "domain_id");
    // DDS maps a domain to UDP ports; above 232 the default port mapping overflows.
    if (g.domain_id < 0 || g.domain_id > 232)
      fail(file, graph["domain_id"], "domain_id must be in 0..232");
  }
  if (graph["discovery_server"]) {
    g.discovery_server = scalar<std::string>(file, graph["discovery_server"], "discovery_server");
  }
  if (graph["discovery_peers"]) {
    const YAML::Node& peers = graph["discovery_peers"];
    if (!peers.IsSequence()) fail(file, peers, "discovery_peers must be a list of IPv4 addresses");
    g.discovery_peers.clear();  // an overlay's list replaces its base's
    for (const auto& p : peers) {
      const auto ip = scalar<std::string>(file, p, "discovery peer");
      in_addr parsed{};
      if (inet_pton(AF_INET, ip.c_str(), &parsed) != 1)
        fail(file, p, "discovery peer '" + ip + "' is not an IPv4 address");
      g.discovery_peers.push_back(ip);
    }
  }
  if (graph["loopback_only"])
    g.loopback_only = scalar<bool>(file, graph["loopback_only"], "loopback_only");
}

void parse_security(const std::string& file, const YAML::Node& security, GraphSpec& g) {
  if (!security.IsMap()) fail(file, security, "security must be a map {directory: DIR}");
  only_keys(file, security, {"directory"}, "'security'");
  if (!security["directory"]) fail(file, security, "security needs a directory");
  const auto dir = scalar<std::string>(file, security["directory"], "directory");
  if (dir.empty()) fail(file, security["directory"], "security directory must not be empty");
  std::filesystem::path path(dir);
  if (path.is_relative()) path = std::filesystem::path(file).parent_path() / path;
  // Absolute, so that the graph written back (write_graph) names the same folder.
  g.security_dir = std::filesystem::absolute(path).lexically_normal().string();
}

std::vector<std::string> parse_hosts(const std::string& file, const YAML::Node& hosts) {
  if (!hosts.IsSequence()) fail(file, hosts, "hosts must be a list of host names");
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const auto& h : hosts) {
    const auto name = scalar<std::string>(file, h, "host name");
    if (!seen.insert(name).second) fail(file, h, "host '" + name + "' listed twice");
    out.push_back(name);
  }
  return out;
}

ComponentSpec parse_component(const std::string& file, const YAML::Node& node,
                              const std::set<std::string>& hosts,
                              const graph_parts::ListContext& context) {
  const bool included = context.included;
  only_keys(file, node, {"name", "type", "host", "namespace", "parameters", "remap"},
            "a component");
  ComponentSpec c;
  c.origin = at(file, node);
  if (!node["name"]) fail(file, node, "component without 'name'");
  if (!node["type"]) fail(file, node, "component without 'type'");
  c.name = scalar<std::string>(file, node["name"], "name");
  c.type = scalar<std::string>(file, node["type"], "type");
  c.origin = at(file, node["name"]);
  if (node["host"]) {
    // An included file serves graphs of other hosts: the graph that includes it places it.
    if (included)
      fail(file, node["host"],
           "component '" + c.name +
               "' of an included file names a host; give it in the include (host:)");
    c.host = scalar<std::string>(file, node["host"], "host");
    if (!hosts.empty() && !hosts.count(c.host))
      fail(file, node["host"],
           "component '" + c.name + "' is on unknown host '" + c.host +
               "' (hosts: " + joined(hosts) + ")");
  }
  c.topic_namespace = node["namespace"] ? graph_names::nested_namespace(file, node["namespace"],
                                                                        context.topic_namespace)
                                        : context.topic_namespace;
  c.parameters = node["parameters"] ? node["parameters"] : YAML::Node(YAML::NodeType::Map);
  if (!c.parameters.IsMap() && !c.parameters.IsNull()) {
    fail(file, node["parameters"], "parameters of '" + c.name + "' must be a map");
  }
  if (node["remap"]) graph_parts::parse_remaps(file, node["remap"], c, false);
  return c;
}

}  // namespace

std::string ComponentSpec::topic_of(const std::string& port) const {
  return port_topic(remaps, topic_namespace, port);
}

ComponentSpec* GraphSpec::find_component(std::string_view name) {
  for (auto& c : components) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

TopicQos GraphSpec::qos_of(const std::string& topic) const {
  auto it = topics.find(topic);
  return it == topics.end() ? TopicQos{} : it->second.qos;
}

namespace graph_parts {

// A chain of overlays and includes deeper than this is a loop or a mistake rather than a layout.
constexpr std::size_t kMaxExtendsDepth = 8;

ReferencedFile read_referenced(const std::string& file, const YAML::Node& node,
                               const std::string& key, const Chain& chain) {
  const auto named = scalar<std::string>(file, node, key);
  if (named.empty()) fail(file, node, key + " must name a graph file");
  namespace fs = std::filesystem;
  fs::path path(named);
  if (path.is_relative()) path = fs::path(file).parent_path() / path;
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(path, ec);
  ReferencedFile ref;
  ref.label = path.lexically_normal().string();
  ref.key = ec ? ref.label : canonical.string();
  if (std::find(chain.begin(), chain.end(), ref.key) != chain.end())
    fail(file, node, key + " '" + named + "' loops back to a graph being loaded");
  if (chain.size() >= kMaxExtendsDepth)
    fail(file, node,
         "more than " + std::to_string(kMaxExtendsDepth) + " graphs extend or include one another");
  std::ifstream in(path);
  if (!in)
    fail(
        file, node,
        std::string(key == "extends" ? "cannot open base graph '" : "cannot open included file '") +
            path.string() + "'");
  std::stringstream text;
  text << in.rdbuf();
  ref.text = text.str();
  return ref;
}

YAML::Node load_yaml(const std::string& text, const std::string& file) {
  require_utf8(text, file);
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw GraphError(file + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
}

void parse_topics(const std::string& file, const YAML::Node& topics, GraphSpec& g,
                  bool may_replace) {
  if (!topics.IsMap())
    fail(file, topics,
         "topics must be a map /name: {type, reliability, durability, depth, observe, external}");
  std::set<std::string> here;
  for (const auto& kv : topics) {
    const auto name = key_text(file, kv.first);
    auto it = g.topics.find(name);
    if (it != g.topics.end() && (!may_replace || here.count(name)))
      fail(file, kv.first,
           "topic '" + name + "' declared twice (first at " + it->second.origin + ")");
    here.insert(name);
    g.topics[name] = parse_topic(file, name, kv.second);
  }
}

void parse_remaps(const std::string& file, const YAML::Node& remap, ComponentSpec& c,
                  bool may_replace) {
  if (!remap.IsMap()) fail(file, remap, "remap of '" + c.name + "' must be a map port: topic");
  std::set<std::string> here;
  for (const auto& kv : remap) {
    const auto port = scalar<std::string>(file, kv.first, "remap port");
    // yaml-cpp keeps both entries of a repeated key; the map below would keep the last one.
    if (here.count(port) || (!may_replace && c.remaps.count(port)))
      fail(file, kv.first, "remap port '" + port + "' of '" + c.name + "' given twice");
    here.insert(port);
    const auto topic =
        graph_names::resolved_topic(file, kv.second, "remap target", c.topic_namespace);
    c.remap_origins[port] = at(file, kv.first);
    c.remaps[port] = topic;
  }
}

void append_components(const std::string& file, const YAML::Node& components, GraphSpec& g,
                       ListContext context) {
  if (!components.IsSequence()) fail(file, components, "components must be a list");
  const std::set<std::string> host_set(g.hosts.begin(), g.hosts.end());
  for (const auto& node : components) {
    if (node.IsMap() && node["include"]) {
      append_include(file, node, g, context);
      continue;
    }
    ComponentSpec c = parse_component(file, node, host_set, context);
    if (const ComponentSpec* first = g.find_component(c.name))
      fail(file, node["name"],
           "component name '" + c.name + "' used twice (first at " + first->origin + ")");
    g.components.push_back(std::move(c));
  }
}

std::string component_names(const GraphSpec& g) {
  std::string out;
  for (const auto& c : g.components) out += (out.empty() ? "" : ", ") + c.name;
  return out;
}

}  // namespace graph_parts

namespace {

using namespace graph_parts;

GraphSpec parse_text(const std::string& yaml_text, const std::string& file, Chain& chain,
                     RobotSection& robot);

// An overlay: a base graph (`extends`, a path relative to the overlay) with its graph settings,
// hosts, topics, component hosts (`place`) and parameter values changed, and components added,
// so that a layout such as the simulation split over the robot's boards is written once, beside
// the graph it splits, and follows every change of it.
GraphSpec parse_overlay(const std::string& file, const YAML::Node& root,
                        const std::shared_ptr<const std::string>& text, Chain& chain,
                        RobotSection& robot) {
  only_keys(file, root,
            {"extends", "graph", "hosts", "topics", "place", "parameters", "components", "security",
             "robot"},
            "a graph overlay");
  const ReferencedFile base = read_referenced(file, root["extends"], "extends", chain);
  chain.push_back(base.key);
  GraphSpec g = parse_text(base.text, base.label, chain, robot);
  chain.pop_back();
  for (auto& c : g.components) {
    if (c.parameters_file.empty()) c.parameters_file = g.file;
  }
  g.file = file;

  if (root["graph"]) parse_graph_section(file, root["graph"], g);
  if (root["security"]) parse_security(file, root["security"], g);
  if (root["robot"]) parse_robot(file, root["robot"], text, robot, chain);
  if (root["hosts"]) g.hosts = parse_hosts(file, root["hosts"]);
  const std::set<std::string> host_set(g.hosts.begin(), g.hosts.end());
  const auto host_list = [&] {
    return host_set.empty() ? std::string("none declared") : joined(host_set);
  };
  std::set<std::string> own_topics;
  if (root["topics"]) {
    parse_topics(file, root["topics"], g, true);
    for (const auto& kv : root["topics"]) own_topics.insert(kv.first.Scalar());
  }
  if (const auto place = root["place"]) {
    if (!place.IsMap()) fail(file, place, "place must be a map component: host");
    std::set<std::string> seen;
    for (const auto& kv : place) {
      const auto name = key_text(file, kv.first);
      if (!seen.insert(name).second) fail(file, kv.first, "component '" + name + "' placed twice");
      ComponentSpec* c = g.find_component(name);
      if (!c)
        fail(file, kv.first,
             "place: the base graph has no component '" + name +
                 "' (components: " + component_names(g) + ")");
      const auto host = scalar<std::string>(file, kv.second, "host");
      if (!host_set.count(host))
        fail(file, kv.second,
             "component '" + name + "' placed on unknown host '" + host +
                 "' (hosts: " + host_list() + ")");
      c->host = host;
    }
  }
  // A host list given or changed here must still hold every host the base's components name.
  for (const auto& c : g.components) {
    if (!c.host.empty() && !host_set.count(c.host))
      throw GraphError(file + ": component '" + c.name + "' (" + c.origin + ") is on host '" +
                       c.host + "', which is not a host of this graph (hosts: " + host_list() +
                       "); place it on one");
  }
  if (root["parameters"]) override_parameters(file, root["parameters"], g, "the base graph");
  if (root["components"])
    append_components(file, root["components"], g, ListContext{own_topics, chain, false, ""});
  return g;
}

GraphSpec parse_text(const std::string& yaml_text, const std::string& file, Chain& chain,
                     RobotSection& robot) {
  const YAML::Node root = load_yaml(yaml_text, file);
  if (!root || !root.IsMap()) throw GraphError(file + ": a graph file must be a YAML map");
  const auto text = std::make_shared<const std::string>(yaml_text);
  if (root["extends"]) return parse_overlay(file, root, text, chain, robot);
  only_keys(file, root,
            {"graph", "hosts", "topics", "namespace", "components", "security", "robot"},
            "the graph file");

  GraphSpec g;
  g.file = file;
  if (const auto graph = root["graph"]) parse_graph_section(file, graph, g);
  if (const auto security = root["security"]) parse_security(file, security, g);
  if (const auto section = root["robot"]) parse_robot(file, section, text, robot, chain);
  if (const auto hosts = root["hosts"]) g.hosts = parse_hosts(file, hosts);
  std::set<std::string> own_topics;
  if (const auto topics = root["topics"]) {
    parse_topics(file, topics, g, false);
    for (const auto& [name, topic] : g.topics) own_topics.insert(name);
  }
  const auto components = root["components"];
  if (!components) throw GraphError(file + ": the graph has no 'components' list");
  const std::string topic_namespace =
      root["namespace"] ? graph_names::nested_namespace(file, root["namespace"], "") : "";
  append_components(file, components, g, ListContext{own_topics, chain, false, topic_namespace});
  return g;
}

}  // namespace

GraphSpec parse_graph(const std::string& yaml_text, const std::string& file) {
  Chain chain;
  std::error_code ec;
  const auto canonical = std::filesystem::weakly_canonical(file, ec);
  chain.push_back(ec ? file : canonical.string());
  RobotSection robot;
  GraphSpec g = parse_text(yaml_text, file, chain, robot);
  // Once the whole graph is read, so that an overlay's robot values reach its base's components.
  fill_robot_values(robot, g);
  return g;
}

GraphSpec load_graph(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw GraphError(path.string() + ": cannot open graph file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_graph(text.str(), path.string());
}

}  // namespace engrais::composition
