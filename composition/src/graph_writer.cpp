#include <yaml-cpp/yaml.h>

#include <cstdio>

#include "engrais/composition/graph.hpp"

namespace engrais::composition {

namespace {

// Seconds with every digit a double holds, so that reading it back gives the same nanoseconds
// within the one that a truncating conversion may lose.
std::string exact_seconds(Duration d) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", to_seconds(d));
  return buf;
}

}  // namespace

std::string write_graph(const GraphSpec& g) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "graph" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << YAML::DoubleQuoted << g.name;
  out << YAML::Key << "seed" << YAML::Value << g.seed;
  out << YAML::Key << "clock" << YAML::Value
      << (g.clock == ClockKind::kVirtual ? "virtual" : "steady");
  if (g.duration) out << YAML::Key << "duration" << YAML::Value << exact_seconds(*g.duration);
  out << YAML::Key << "domain_id" << YAML::Value << g.domain_id;
  out << YAML::Key << "discovery_server" << YAML::Value << YAML::DoubleQuoted << g.discovery_server;
  if (!g.discovery_peers.empty()) {
    out << YAML::Key << "discovery_peers" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& p : g.discovery_peers) out << YAML::DoubleQuoted << p;
    out << YAML::EndSeq;
  }
  out << YAML::EndMap;
  if (!g.security_dir.empty()) {
    out << YAML::Key << "security" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "directory" << YAML::Value << YAML::DoubleQuoted << g.security_dir;
    out << YAML::EndMap;
  }
  out << YAML::Key << "hosts" << YAML::Value << YAML::BeginSeq;
  for (const auto& h : g.hosts) out << YAML::DoubleQuoted << h;
  out << YAML::EndSeq;
  out << YAML::Key << "topics" << YAML::Value << YAML::BeginMap;
  for (const auto& [name, t] : g.topics) {
    out << YAML::Key << YAML::DoubleQuoted << name << YAML::Value << YAML::BeginMap;
    if (!t.type.empty()) out << YAML::Key << "type" << YAML::Value << YAML::DoubleQuoted << t.type;
    out << YAML::Key << "reliability" << YAML::Value
        << (t.qos.reliable ? "reliable" : "best_effort");
    out << YAML::Key << "durability" << YAML::Value
        << (t.qos.transient_local ? "transient_local" : "volatile");
    out << YAML::Key << "depth" << YAML::Value << t.qos.depth;
    if (t.observe) out << YAML::Key << "observe" << YAML::Value << true;
    if (t.external) out << YAML::Key << "external" << YAML::Value << true;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::Key << "components" << YAML::Value << YAML::BeginSeq;
  for (const auto& c : g.components) {
    out << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << YAML::DoubleQuoted << c.name;
    out << YAML::Key << "type" << YAML::Value << YAML::DoubleQuoted << c.type;
    if (!c.host.empty()) out << YAML::Key << "host" << YAML::Value << YAML::DoubleQuoted << c.host;
    // Absolute, and the remaps resolved: the written graph needs no include or outer namespace.
    if (!c.topic_namespace.empty())
      out << YAML::Key << "namespace" << YAML::Value << YAML::DoubleQuoted << c.topic_namespace;
    out << YAML::Key << "parameters" << YAML::Value << c.parameters;
    out << YAML::Key << "remap" << YAML::Value << YAML::BeginMap;
    for (const auto& [port, topic] : c.remaps)
      out << YAML::Key << YAML::DoubleQuoted << port << YAML::Value << YAML::DoubleQuoted << topic;
    out << YAML::EndMap;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

bool same_graph(const GraphSpec& a, const GraphSpec& b, std::string* why) {
  auto differ = [&](const std::string& what) {
    if (why) *why = what;
    return false;
  };
  const auto close = [](std::optional<Duration> x, std::optional<Duration> y) {
    if (x.has_value() != y.has_value()) return false;
    return !x || (*x - *y <= Duration{1} && *y - *x <= Duration{1});
  };
  if (a.name != b.name) return differ("name");
  if (a.seed != b.seed) return differ("seed");
  if (a.clock != b.clock) return differ("clock");
  if (!close(a.duration, b.duration)) return differ("duration");
  if (a.domain_id != b.domain_id) return differ("domain_id");
  if (a.discovery_server != b.discovery_server) return differ("discovery_server");
  if (a.discovery_peers != b.discovery_peers) return differ("discovery_peers");
  if (a.security_dir != b.security_dir) return differ("security");
  if (a.hosts != b.hosts) return differ("hosts");
  if (a.topics.size() != b.topics.size()) return differ("number of topics");
  for (const auto& [name, t] : a.topics) {
    const auto it = b.topics.find(name);
    if (it == b.topics.end()) return differ("topic " + name);
    const TopicSpec& u = it->second;
    if (t.type != u.type || t.qos.reliable != u.qos.reliable ||
        t.qos.transient_local != u.qos.transient_local || t.qos.depth != u.qos.depth ||
        t.observe != u.observe || t.external != u.external)
      return differ("topic " + name);
  }
  if (a.components.size() != b.components.size()) return differ("number of components");
  for (std::size_t i = 0; i < a.components.size(); ++i) {
    const ComponentSpec& c = a.components[i];
    const ComponentSpec& d = b.components[i];
    if (c.name != d.name || c.type != d.type || c.host != d.host ||
        c.topic_namespace != d.topic_namespace || c.remaps != d.remaps)
      return differ("component " + c.name);
    if (YAML::Dump(c.parameters) != YAML::Dump(d.parameters))
      return differ("parameters of " + c.name);
  }
  return true;
}

}  // namespace engrais::composition
