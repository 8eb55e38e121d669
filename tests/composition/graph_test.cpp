// Graph files: each mistake is its own GraphError naming file, line and what is wrong; and the
// host's checks and warnings on a parsed graph.
#include <gtest/gtest.h>

#include <filesystem>

#include "error_of.hpp"

#include "engrais/composition/error.hpp"
#include "engrais/composition/graph.hpp"
#include "engrais/composition/host.hpp"
#include "test_components.hpp"

namespace engrais::composition {
namespace {

using testing::lines;

using engrais::composition::test_support::error_of;

std::string parse_error(const std::string& text) {
  return error_of([&] { parse_graph(text, "g.yaml"); });
}

// Builds the host for a graph text (in one process unless `host` is given).
std::unique_ptr<Host> make_host(const std::string& text, const std::string& host = {},
                                std::shared_ptr<MemorySink> sink = {}) {
  HostOptions options;
  options.host = host;
  options.log_sink = sink ? sink : std::make_shared<MemorySink>();
  return std::make_unique<Host>(parse_graph(text, "g.yaml"), options);
}

std::string host_error(const std::string& text, const std::string& host = {}) {
  return error_of([&] { make_host(text, host); });
}

const std::vector<std::string> kHead{"graph: {name: t, seed: 1}",  // 1
                                     "hosts: [a, b]",              // 2
                                     "components:"};               // 3

std::string with_components(const std::vector<std::string>& rows) {
  std::vector<std::string> all = kHead;
  all.insert(all.end(), rows.begin(), rows.end());
  return lines(all);
}

TEST(GraphFile, DemoGraphLoads) {
  const GraphSpec g = load_graph(ENGRAIS_DEMO_GRAPH);
  EXPECT_EQ(g.name, "demo");
  EXPECT_EQ(g.hosts, (std::vector<std::string>{"source", "sink"}));
  ASSERT_EQ(g.components.size(), 2u);
  EXPECT_EQ(g.components[0].host, "source");
  const TopicQos qos = g.qos_of("/demo/count");
  EXPECT_TRUE(qos.reliable);
  EXPECT_TRUE(qos.transient_local);
  EXPECT_EQ(qos.depth, 1000);
}

TEST(GraphFile, MissingFile) {
  const std::string what = error_of([] { load_graph("/nonexistent/graph.yaml"); });
  EXPECT_CONTAINS(what, "/nonexistent/graph.yaml: cannot open graph file");
}

TEST(GraphFile, YamlSyntaxErrorHasLine) {
  const std::string what =
      parse_error(lines({"graph: {name: t}", "components:", "  - name: [unclosed", "    type: x"}));
  EXPECT_CONTAINS(what, "YAML syntax error");
  EXPECT_EQ(what.rfind("g.yaml:", 0), 0u) << what;
  // yaml-cpp reports the flow sequence left open on the line where it notices.
  EXPECT_TRUE(what.find("g.yaml:3:") == 0 || what.find("g.yaml:4:") == 0) << what;
}

TEST(GraphFile, UnknownTopLevelKey) {
  const std::string what = parse_error(lines({"graph: {name: t}", "compnents: []"}));
  EXPECT_CONTAINS(what, "g.yaml:2:1: unknown key 'compnents' in the graph file");
  EXPECT_CONTAINS(what, "allowed: components, graph, hosts, namespace, robot, security, topics");
}

TEST(GraphFile, UnknownKeyInGraphSection) {
  const std::string what =
      parse_error(lines({"graph:", "  name: t", "  sed: 1", "components: []"}));
  EXPECT_CONTAINS(what, "g.yaml:3:3: unknown key 'sed' in 'graph'");
}

TEST(GraphFile, UnknownKeyInAComponent) {
  const std::string what =
      parse_error(with_components({"  - name: c", "    type: engrais::DemoCounter", "    host: a",
                                   "    parameter: {count: 1}"}));
  EXPECT_CONTAINS(what, "g.yaml:7:5: unknown key 'parameter' in a component");
  EXPECT_CONTAINS(what, "allowed: host, name, namespace, parameters, remap, type");
}

TEST(GraphFile, UnknownComponentType) {
  const std::string what = host_error(with_components({"  - name: c", "    type: DemoCounter"}));
  EXPECT_CONTAINS(what, "g.yaml:4:11: unknown component type 'DemoCounter'");
  EXPECT_CONTAINS(what, "engrais::DemoCounter");
  EXPECT_CONTAINS(what, "engrais::DemoChecker");
}

TEST(GraphFile, TopicUsedWithTwoDifferentTypes) {
  const std::string what = host_error(
      with_components({"  - {name: counter, type: engrais::DemoCounter, remap: {count: /x}}",
                       "  - {name: lidar, type: test::ScanSink, remap: {scan: /x}}"}));
  EXPECT_CONTAINS(what, "g.yaml:5:");
  EXPECT_CONTAINS(what, "component 'lidar' subscribes to '/x' as sensor_msgs/msg/LaserScan");
  EXPECT_CONTAINS(what, "g.yaml:4:");
  EXPECT_CONTAINS(what, "component 'counter'");
  EXPECT_CONTAINS(what, "engrais_msgs/msg/Count");
}

TEST(GraphFile, TopicDeclaredTwiceInTheTopicsSection) {
  const std::string what =
      parse_error(lines({"topics:", "  /x: {type: engrais_msgs/msg/Count}",
                         "  /x: {type: sensor_msgs/msg/LaserScan}", "components: []"}));
  EXPECT_CONTAINS(what, "g.yaml:3:3: topic '/x' declared twice");
}

TEST(GraphFile, RepeatedKeysAreErrors) {
  // yaml-cpp accepts a repeated key and silently reads only the first.
  EXPECT_CONTAINS(parse_error(with_components({"  - name: c", "    type: engrais::DemoCounter",
                                               "    type: engrais::DemoChecker"})),
                  "g.yaml:6:5: key 'type' given twice in a component");
  EXPECT_CONTAINS(host_error(with_components({"  - name: c", "    type: engrais::DemoCounter",
                                              "    parameters: {count: 1, count: 2}"})),
                  "g.yaml:6:28: component 'c': parameter 'count' given twice");
}

TEST(GraphFile, ComponentTypeAgainstTheTopicsSection) {
  const std::string what =
      host_error(lines({"topics:", "  /x: {type: sensor_msgs/msg/LaserScan}", "components:",
                        "  - {name: counter, type: engrais::DemoCounter, remap: {count: /x}}"}));
  EXPECT_CONTAINS(what, "component 'counter' publishes '/x' as engrais_msgs/msg/Count");
  EXPECT_CONTAINS(what, "g.yaml:2:");
  EXPECT_CONTAINS(what, "(topics section) declared it as sensor_msgs/msg/LaserScan");
}

TEST(GraphFile, MissingRequiredParameter) {
  std::string what = host_error(
      with_components({"  - name: amp", "    type: test::NeedsGain", "    parameters: {gian: 2}"}));
  EXPECT_CONTAINS(what, "g.yaml:6:17: component 'amp': missing required parameter 'gain'");
  // Without a parameters block the message still points at the component.
  what = host_error(with_components({"  - name: amp", "    type: test::NeedsGain"}));
  EXPECT_CONTAINS(what, "g.yaml:4:11: component 'amp': missing required parameter 'gain'");
}

TEST(GraphFile, UnknownParameterNamesLineAndKnownKeys) {
  const std::string what =
      host_error(with_components({"  - name: counter", "    type: engrais::DemoCounter",
                                  "    parameters:", "      count: 3", "      perod: 0.1"}));
  EXPECT_CONTAINS(what, "g.yaml:8:7: component 'counter': unknown parameter 'perod'");
  EXPECT_CONTAINS(what, "(known: count, period)");
}

TEST(GraphFile, WrongParameterType) {
  const std::string what = host_error(with_components(
      {"  - name: counter", "    type: engrais::DemoCounter", "    parameters: {count: many}"}));
  EXPECT_CONTAINS(what, "g.yaml:6:");
  EXPECT_CONTAINS(what, "component 'counter': parameter 'count': expected a non-negative integer");
}

TEST(GraphFile, NestedParameterBlock) {
  const auto host = make_host(with_components(
      {"  - name: l", "    type: test::NestedLidar", "    parameters: {lidar: {range: 3}}"}));
  const auto* lidar = dynamic_cast<const testing::NestedLidar*>(host->find_component("l"));
  ASSERT_NE(lidar, nullptr);
  EXPECT_EQ(lidar->range(), 3.0);  // read from the block, not the default of 10
  const std::string what =
      host_error(with_components({"  - name: l", "    type: test::NestedLidar",
                                  "    parameters:", "      lidar:", "        rang: 3"}));
  EXPECT_CONTAINS(what,
                  "g.yaml:8:9: component 'l' > lidar: unknown parameter 'rang' (known: range)");
}

TEST(GraphFile, LoopbackOnlyIsReadFromTheGraphSection) {
  EXPECT_FALSE(parse_graph(lines({"graph: {name: t}", "components: []"}), "g.yaml").loopback_only);
  EXPECT_TRUE(
      parse_graph(lines({"graph: {name: t, loopback_only: true}", "components: []"}), "g.yaml")
          .loopback_only);
  EXPECT_CONTAINS(parse_error(lines({"graph: {loopback_only: maybe}", "components: []"})),
                  "loopback_only");
}

TEST(GraphFile, DiscoveryPeersAreIpv4AddressesWrittenBack) {
  const GraphSpec g = parse_graph(
      lines({"graph: {discovery_peers: [10.0.0.1, 10.0.0.2]}", "components: []"}), "g.yaml");
  EXPECT_EQ(g.discovery_peers, (std::vector<std::string>{"10.0.0.1", "10.0.0.2"}));
  std::string why;
  EXPECT_TRUE(same_graph(g, parse_graph(write_graph(g), "back.yaml"), &why)) << why;
  GraphSpec other = g;
  other.discovery_peers.pop_back();
  EXPECT_FALSE(same_graph(g, other));
  EXPECT_CONTAINS(
      parse_error(lines({"graph: {discovery_peers: [10.0.0.1, robot.local]}", "components: []"})),
      "g.yaml:1:37: discovery peer 'robot.local' is not an IPv4 address");
  EXPECT_CONTAINS(parse_error(lines({"graph: {discovery_peers: 10.0.0.1}", "components: []"})),
                  "discovery_peers must be a list");
}

TEST(GraphFile, ObservedTopicsAreReadAndWrittenBack) {
  const GraphSpec g =
      parse_graph(lines({"topics:", "  /a: {type: engrais_msgs/msg/Count, observe: true}",
                         "  /b: {type: engrais_msgs/msg/Count}", "components: []"}),
                  "g.yaml");
  EXPECT_TRUE(g.topics.at("/a").observe);
  EXPECT_FALSE(g.topics.at("/b").observe);
  const GraphSpec back = parse_graph(write_graph(g), "back.yaml");
  std::string why;
  EXPECT_TRUE(same_graph(g, back, &why)) << why;
  EXPECT_TRUE(back.topics.at("/a").observe);
  GraphSpec other = g;
  other.topics.at("/a").observe = false;
  EXPECT_FALSE(same_graph(g, other));
  EXPECT_CONTAINS(parse_error(lines({"topics:", "  /a: {observe: often}", "components: []"})),
                  "observe");
}

TEST(GraphFile, SecurityDirectoryIsRelativeToTheGraphFile) {
  const GraphSpec g =
      parse_graph(lines({"security: {directory: certs}", "components: []"}), "robot/g.yaml");
  EXPECT_EQ(g.security_dir,
            (std::filesystem::current_path() / "robot" / "certs").lexically_normal().string());
  EXPECT_EQ(parse_graph(lines({"components: []"}), "g.yaml").security_dir, "");
  std::string why;
  EXPECT_TRUE(same_graph(g, parse_graph(write_graph(g), "robot/back.yaml"), &why)) << why;
  EXPECT_CONTAINS(parse_error(lines({"security: {dir: certs}", "components: []"})), "'dir'");
  EXPECT_CONTAINS(parse_error(lines({"security: certs", "components: []"})), "security must be");
}

TEST(GraphFile, ComponentRangeCheck) {
  const std::string what = host_error(with_components(
      {"  - name: counter", "    type: engrais::DemoCounter", "    parameters: {period: -1}"}));
  EXPECT_CONTAINS(what, "g.yaml:6:");
  EXPECT_CONTAINS(what, "parameter 'period': must be positive");
}

TEST(GraphFile, DuplicateComponentName) {
  const std::string what = parse_error(with_components(
      {"  - {name: c, type: engrais::DemoCounter}", "  - {name: c, type: engrais::DemoChecker}"}));
  EXPECT_CONTAINS(what, "g.yaml:5:12: component name 'c' used twice");
}

TEST(GraphFile, ComponentOnAnUnknownHost) {
  const std::string what =
      parse_error(with_components({"  - {name: c, type: engrais::DemoCounter, host: robot}"}));
  EXPECT_CONTAINS(what, "g.yaml:4:");
  EXPECT_CONTAINS(what, "component 'c' is on unknown host 'robot' (hosts: a, b)");
}

TEST(GraphFile, BadQosValues) {
  auto topic = [](const std::string& qos) {
    return parse_error(lines({"topics:", "  /x: {" + qos + "}", "components: []"}));
  };
  EXPECT_CONTAINS(topic("reliability: sometimes"),
                  "g.yaml:2:21: reliability must be 'reliable' or 'best_effort', got 'sometimes'");
  EXPECT_CONTAINS(topic("durability: forever"),
                  "g.yaml:2:20: durability must be 'volatile' or 'transient_local', got 'forever'");
  EXPECT_CONTAINS(topic("depth: 0"), "g.yaml:2:15: depth must be at least 1");
  EXPECT_CONTAINS(topic("depth: ten"), "g.yaml:2:15: depth: cannot read 'ten'");
  EXPECT_CONTAINS(topic("history: 3"), "g.yaml:2:8: unknown key 'history' in topic '/x'");
  EXPECT_CONTAINS(parse_error(lines({"topics:", "  x: {depth: 1}", "components: []"})),
                  "topic 'x' must start with '/'");
}

TEST(GraphFile, BadGraphSectionValues) {
  EXPECT_CONTAINS(parse_error(lines({"graph: {clock: sundial}", "components: []"})),
                  "g.yaml:1:16: clock must be 'virtual' or 'steady', got 'sundial'");
  EXPECT_CONTAINS(parse_error(lines({"graph: {duration: -3}", "components: []"})),
                  "g.yaml:1:19: duration must be a positive number of seconds");
  EXPECT_CONTAINS(parse_error(lines({"graph: {seed: -3}", "components: []"})),
                  "g.yaml:1:15: seed: cannot read '-3'");
  EXPECT_CONTAINS(parse_error(lines({"graph: {name: t}"})),
                  "g.yaml: the graph has no 'components'");
  EXPECT_CONTAINS(parse_error(lines({"hosts: [a, a]", "components: []"})),
                  "g.yaml:1:12: host 'a' listed twice");
}

TEST(GraphFile, HostNotInTheGraph) {
  const std::string text = with_components({"  - {name: c, type: engrais::DemoCounter, host: a}"});
  const std::string what = host_error(text, "robot");
  EXPECT_CONTAINS(what, "g.yaml: --host 'robot' is not a host of this graph (hosts: a, b)");
}

TEST(GraphFile, SplitGraphNeedsAHostForEveryComponent) {
  const std::string what =
      host_error(with_components({"  - {name: c, type: engrais::DemoCounter, host: a}",
                                  "  - {name: d, type: engrais::DemoChecker}"}),
                 "a");
  EXPECT_CONTAINS(what, "g.yaml:5:12: component 'd' has no host");
}

TEST(Host, TopicWithSubscribersButNoPublisherWarns) {
  auto sink = std::make_shared<MemorySink>();
  auto host =
      make_host(with_components({"  - {name: checker, type: engrais::DemoChecker}"}), {}, sink);
  ASSERT_EQ(host->warnings().size(), 1u);
  EXPECT_EQ(host->warnings()[0], "topic '/count' has subscribers but no publisher");
  EXPECT_TRUE(sink->contains("topic '/count' has subscribers but no publisher"));
  // The checker then times out (virtual time, so instantly) and fails the run.
  EXPECT_EQ(host->run(), 1);
  EXPECT_TRUE(sink->contains("FAIL: timeout"));
}

TEST(Host, ATopicMarkedExternalNeedsNoPublisherInTheGraph) {
  auto sink = std::make_shared<MemorySink>();
  auto host = make_host(
      lines({"graph: {name: t, seed: 1}", "hosts: [a, b]", "topics:", "  /count: {external: true}",
             "components:", "  - {name: checker, type: engrais::DemoChecker}"}),
      {}, sink);
  EXPECT_TRUE(host->warnings().empty());
  EXPECT_FALSE(sink->contains("has subscribers but no publisher"));
  const GraphSpec g =
      parse_graph(lines({"topics:", "  /a: {external: true}", "components: []"}), "g.yaml");
  std::string why;
  EXPECT_TRUE(same_graph(g, parse_graph(write_graph(g), "back.yaml"), &why)) << why;
  EXPECT_TRUE(parse_graph(write_graph(g), "back.yaml").topics.at("/a").external);
}

TEST(Host, CompleteGraphHasNoWarnings) {
  auto host = make_host(with_components(
      {"  - {name: counter, type: engrais::DemoCounter, parameters: {count: 5}}",
       "  - {name: checker, type: engrais::DemoChecker, parameters: {expected: 5}}"}));
  EXPECT_TRUE(host->warnings().empty());
  EXPECT_EQ(host->local_components(), (std::vector<std::string>{"counter", "checker"}));
}

TEST(Host, DemoGraphRunsInOneProcess) {
  auto sink = std::make_shared<MemorySink>();
  HostOptions options;
  options.log_sink = sink;
  Host host(load_graph(ENGRAIS_DEMO_GRAPH), options);
  EXPECT_EQ(host.run(), 0);
  EXPECT_TRUE(sink->contains("OK: received 200 of 200 messages in order"));
  EXPECT_EQ(host.executor().clock().now(), std::chrono::milliseconds(1000));
  EXPECT_EQ(host.dds(), nullptr);
}

TEST(Host, DurationOptionEndsTheRun) {
  auto sink = std::make_shared<MemorySink>();
  HostOptions options;
  options.log_sink = sink;
  options.duration = std::chrono::milliseconds(100);
  Host host(load_graph(ENGRAIS_DEMO_GRAPH), options);
  EXPECT_EQ(host.run(), 0);
  EXPECT_FALSE(sink->contains("OK: received"));
  EXPECT_EQ(host.executor().clock().now(), std::chrono::milliseconds(100));
}

}  // namespace
}  // namespace engrais::composition
