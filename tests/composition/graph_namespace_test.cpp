// Namespaces (`namespace:` on a component, an include or a graph file), as in ROS 2: a port that
// is not remapped is NAMESPACE/PORT, a relative remap target resolves in the component's
// namespace and an absolute one stays; an include's namespace holds the included components'.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

#include "engrais/composition/graph.hpp"
#include "engrais/composition/host.hpp"
#include "error_of.hpp"
#include "graph_file_fixture.hpp"
#include "test_components.hpp"

namespace engrais::composition {
namespace {

namespace fs = std::filesystem;
using test_support::error_of;
using testing::lines;

// "component.port" -> topic of every port of the graph's components.
std::map<std::string, std::string> topics_of(const GraphSpec& g) {
  std::map<std::string, std::string> out;
  for (const auto& [component, ports] : check_graph(g, false).port_topics) {
    for (const auto& [port, topic] : ports) out[component + "." + port] = topic;
  }
  return out;
}

std::map<std::string, std::string> topics_of(const std::vector<std::string>& rows) {
  return topics_of(parse_graph(lines(rows), "g.yaml"));
}

std::string parse_error(const std::vector<std::string>& rows) {
  return error_of([&] { parse_graph(lines(rows), "g.yaml"); });
}

constexpr const char* kCounter = "type: engrais::DemoCounter, parameters: {count: 1, period: 1}";

TEST(GraphNamespace, PortsAndRelativeRemapsResolveInTheComponentsNamespace) {
  const auto topics = topics_of({
      "components:",
      std::string("  - {name: a, namespace: front, ") + kCounter + "}",
      std::string("  - {name: b, namespace: front/left, remap: {count: total}, ") + kCounter + "}",
      std::string("  - {name: c, namespace: front, remap: {count: /total}, ") + kCounter + "}",
      "  - {name: d, namespace: /, type: test::Echo}",
      "  - {name: e, namespace: /back, type: test::Echo}",
      "  - {name: f, type: test::Echo, remap: {count: relative/to/root}}",
  });
  EXPECT_EQ(topics.at("a.count"), "/front/count");
  EXPECT_EQ(topics.at("b.count"), "/front/left/total");
  EXPECT_EQ(topics.at("c.count"), "/total");
  EXPECT_EQ(topics.at("d.count"), "/count");
  EXPECT_EQ(topics.at("e.count"), "/back/count");
  EXPECT_EQ(topics.at("f.count"), "/relative/to/root");
}

TEST(GraphNamespace, AGraphFilesNamespaceHoldsItsComponents) {
  const auto topics = topics_of({
      "namespace: robot",
      "components:",
      "  - {name: a, type: test::Echo}",
      "  - {name: b, namespace: front, type: test::Echo}",
      "  - {name: c, namespace: /elsewhere, type: test::Echo}",
      "  - {name: d, namespace: /, type: test::Echo}",
  });
  EXPECT_EQ(topics.at("a.count"), "/robot/count");
  EXPECT_EQ(topics.at("b.count"), "/robot/front/count");
  EXPECT_EQ(topics.at("c.count"), "/elsewhere/count");
  EXPECT_EQ(topics.at("d.count"), "/count");
}

class GraphNamespaceInclude : public test_support::GraphFileTest {
 protected:
  GraphNamespaceInclude() : GraphFileTest("engrais_namespace") {}
};

TEST_F(GraphNamespaceInclude, AnIncludesNamespacePrefixesTheIncludedComponents) {
  write("chain.yaml", {"namespace: lidar", "components:", "  - {name: plain, type: test::Echo}",
                       "  - {name: nested, namespace: left, type: test::Echo}",
                       "  - {name: absolute, namespace: /fixed, type: test::Echo}",
                       "  - {name: remapped, type: test::Echo, remap: {count: total}}",
                       "  - {name: overridden, type: test::Echo}"});
  const fs::path path =
      write("graph.yaml",
            {"namespace: robot", "components:", "  - include: chain.yaml", "    namespace: front",
             // An include's remap override resolves in the component's namespace too.
             "    remap: {overridden: {count: sum}}"});
  GraphSpec g = load_graph(path);
  const auto topics = topics_of(g);
  EXPECT_EQ(topics.at("plain.count"), "/robot/front/lidar/count");
  EXPECT_EQ(topics.at("nested.count"), "/robot/front/lidar/left/count");
  EXPECT_EQ(topics.at("absolute.count"), "/fixed/count");
  EXPECT_EQ(topics.at("remapped.count"), "/robot/front/lidar/total");
  EXPECT_EQ(topics.at("overridden.count"), "/robot/front/lidar/sum");
  EXPECT_EQ(g.find_component("plain")->topic_namespace, "/robot/front/lidar");
  EXPECT_EQ(g.find_component("plain")->topic_of("count"), "/robot/front/lidar/count");
}

TEST_F(GraphNamespaceInclude, AWrittenGraphKeepsTheNamespacesAndTheirTopics) {
  write("chain.yaml", {"components:", "  - {name: plain, type: test::Echo}",
                       "  - {name: remapped, namespace: in, type: test::Echo, "
                       "remap: {count: total}}"});
  const fs::path path =
      write("graph.yaml", {"components:", "  - include: chain.yaml", "    namespace: front"});
  const GraphSpec g = load_graph(path);
  const GraphSpec again = parse_graph(write_graph(g), "written.yaml");
  std::string why;
  EXPECT_TRUE(same_graph(g, again, &why)) << why;
  EXPECT_EQ(topics_of(again), topics_of(g));
  EXPECT_EQ(topics_of(again).at("remapped.count"), "/front/in/total");
}

TEST(GraphNamespace, BadNamesAreLocatedErrors) {
  const auto component = [](const std::string& fields) {
    return parse_error({"components:", "  - {name: a, type: test::Echo, " + fields + "}"});
  };
  EXPECT_CONTAINS(component("namespace: 2nd"),
                  "g.yaml:2:44: namespace '2nd' has a segment starting with a digit");
  EXPECT_CONTAINS(component("namespace: front/"), "g.yaml:2:44: namespace 'front/' ends with '/'");
  EXPECT_CONTAINS(component("namespace: a//b"),
                  "g.yaml:2:44: namespace 'a//b' has an empty segment ('//')");
  EXPECT_CONTAINS(component("namespace: a-b"), "g.yaml:2:44: namespace 'a-b' holds '-'");
  EXPECT_CONTAINS(component("namespace: ''"), "g.yaml:2:44: namespace '' is empty");
  EXPECT_CONTAINS(component("namespace: [a]"), "g.yaml:2:44: namespace must be a scalar");
  EXPECT_CONTAINS(component("remap: {count: a b}"), "g.yaml:2:48: remap target 'a b' holds ' '");
  EXPECT_CONTAINS(component("remap: {count: /x/}"), "remap target '/x/' ends with '/'");
  EXPECT_CONTAINS(component("remap: {count: /}"), "remap target '/' is empty");
  EXPECT_CONTAINS(component("remap: {count: ~/x}"), "remap target '~/x' holds '~'");
  EXPECT_CONTAINS(parse_error({"namespace: /x/1", "components: []"}),
                  "g.yaml:1:12: namespace '/x/1' has a segment starting with a digit");
  EXPECT_CONTAINS(parse_error({"topics: {/a.b: {}}", "components: []"}),
                  "g.yaml:1:16: topic '/a.b' holds '.'");
}

TEST_F(GraphNamespaceInclude, BadNamesInIncludesAndOverlaysAreLocated) {
  write("chain.yaml", {"namespace: 9", "components: []"});
  EXPECT_CONTAINS(load_error("graph.yaml", {"components:", "  - include: chain.yaml"}),
                  (dir_ / "chain.yaml").string() + ":1:12: namespace '9' has a segment");
  write("plain.yaml", {"components: []"});
  EXPECT_CONTAINS(
      load_error("graph.yaml", {"components:", "  - include: plain.yaml", "    namespace: a/"}),
      "graph.yaml:3:16: namespace 'a/' ends with '/'");
  write("base.yaml", {"components: []"});
  EXPECT_CONTAINS(load_error("overlay.yaml", {"extends: base.yaml", "namespace: x"}),
                  "overlay.yaml:2:1: unknown key 'namespace' in a graph overlay");
}

}  // namespace
}  // namespace engrais::composition
