#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engrais/composition/clock.hpp"

namespace engrais::composition {

enum class ClockKind { kVirtual, kSteady };

struct TopicQos {
  bool reliable = true;
  bool transient_local = false;
  int depth = 10;
};

struct TopicSpec {
  std::string name;
  std::string type;  // empty: fixed by the components that use it
  TopicQos qos;
  // Written to DDS by the hosts that publish it even when every subscriber is on the same host,
  // so that tools outside the graph (ROS 2's, a laptop) can read it.
  bool observe = false;
  // Fed from outside the graph (an operator's tool, ROS 2's command line): that no component
  // publishes it is no mistake to warn about.
  bool external = false;
  std::string origin;  // "file:line"
};

struct ComponentSpec {
  std::string name;
  std::string type;
  std::string host;  // empty: every host (only allowed in single-process graphs)
  // Where its relative topic names resolve (a port that is not remapped is NAMESPACE/PORT):
  // "/a/b", or empty for the root.
  std::string topic_namespace;
  YAML::Node parameters;
  // The file that the parameter block's positions refer to when it is not the graph's own (a
  // component of an overlay's base graph); empty: GraphSpec::file.
  std::string parameters_file;
  // Parameter values that an overlay set, by dotted path ("fsm.lanes"), with the overlay's file.
  std::map<std::string, std::string> parameter_files;
  std::map<std::string, std::string> remaps;  // port -> absolute topic (resolved when loaded)
  std::map<std::string, std::string> remap_origins;  // port -> "file:line:col" of its key
  std::string origin;

  // The topic of a port (port_topic.hpp): its remap, or NAMESPACE/PORT.
  std::string topic_of(const std::string& port) const;
};

struct GraphSpec {
  std::string file;  // for messages
  std::string name;
  std::uint64_t seed = 0;
  ClockKind clock = ClockKind::kVirtual;
  std::optional<Duration> duration;
  int domain_id = 0;
  std::string discovery_server;  // "ip:port"; empty: ROS_DISCOVERY_SERVER or simple discovery
  bool loopback_only = false;    // Fast DDS through 127.0.0.1 only (dds_loopback.hpp)
  // IPv4 addresses that simple discovery announces itself to by unicast (the boards' own),
  // for a network without multicast where no discovery server may be used (DDS-Security).
  std::vector<std::string> discovery_peers;
  // DDS-Security (`security: {directory: DIR}`, relative to the file that says it): the folder
  // that scripts/make-security.sh filled; empty: no security unless ENGRAIS_DDS_SECURITY names one.
  std::string security_dir;
  std::vector<std::string> hosts;
  std::map<std::string, TopicSpec> topics;
  std::vector<ComponentSpec> components;

  ComponentSpec* find_component(std::string_view name);
  TopicQos qos_of(const std::string& topic) const;
};

// Parses a graph file (docs/graph-files.md); every mistake is a GraphError "file:line:col: what".
// The result is flat: an `include: FILE` item of a components list is that file's components
// (keeping their origins and parameters_file, on the include's host, overrides recorded in
// parameter_files), the robot section's values fill the blocks of the components whose types
// take them (robot_values.hpp), and a file with `extends: BASE.yaml` is the base with its changes
// (the result's `file` is the overlay; the base's components keep their own origins).
GraphSpec load_graph(const std::filesystem::path& path);
GraphSpec parse_graph(const std::string& yaml_text, const std::string& file_label);

// The graph as a graph file (YAML) that parse_graph reads back to the same graph: for a graph
// composed in code (engrais-sim's overrides applied), and for the loader's round-trip fuzzing.
std::string write_graph(const GraphSpec& graph);
// Whether two graphs say the same (origins and file name aside; parameter blocks compared as
// YAML text); `why` names the first difference.
bool same_graph(const GraphSpec& a, const GraphSpec& b, std::string* why = nullptr);

}  // namespace engrais::composition
