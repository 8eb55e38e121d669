// Values that used to pass unchecked: durations beyond the int64-nanosecond clock, remaps of ports
// a component does not have, and the rate limit on log lines that repeat.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engrais/composition/clock.hpp"
#include "engrais/composition/error.hpp"
#include "engrais/composition/graph.hpp"
#include "engrais/composition/host.hpp"
#include "engrais/composition/repeat_limited_log.hpp"
#include "error_of.hpp"
#include "test_components.hpp"

namespace engrais::composition {
namespace {

using test_support::error_of;
using testing::lines;

std::string host_error(const std::string& text) {
  return error_of([&] {
    HostOptions options;
    options.log_sink = std::make_shared<MemorySink>();
    Host host(parse_graph(text, "g.yaml"), options);
  });
}

TEST(Durations, SecondsOutsideTheClockRangeThrowInsteadOfOverflowing) {
  EXPECT_EQ(from_seconds(0.25), std::chrono::milliseconds(250));
  EXPECT_EQ(from_seconds(-2.0), std::chrono::seconds(-2));
  EXPECT_EQ(from_seconds(1e9), std::chrono::seconds(1'000'000'000));
  for (double bad : {std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity(), std::nan(""), 1e300, 9.3e9, 1.1e9}) {
    EXPECT_THROW(from_seconds(bad), std::out_of_range) << bad;
  }
}

TEST(Durations, GraphDurationInfiniteOrHugeIsALocatedError) {
  EXPECT_CONTAINS(error_of([] {
                    parse_graph(lines({"graph: {duration: .inf}", "components: []"}), "g.yaml");
                  }),
                  "g.yaml:1:19: duration: inf s is not a usable duration");
  EXPECT_CONTAINS(error_of([] {
                    parse_graph(lines({"graph: {duration: 1e300}", "components: []"}), "g.yaml");
                  }),
                  "g.yaml:1:19: duration: 1e+300 s is not a usable duration");
}

TEST(Durations, InfinitePeriodIsALocatedParameterError) {
  const std::string what =
      host_error(lines({"components:", "  - name: counter", "    type: engrais::DemoCounter",
                        "    parameters: {period: .inf}"}));
  EXPECT_CONTAINS(what,
                  "g.yaml:4:26: component 'counter': parameter 'period': must be positive and at "
                  "most 1e+09 seconds (got inf)");
}

TEST(Counts, DomainIdAndTopicDepthAreRangeChecked) {
  EXPECT_CONTAINS(error_of([] {
                    parse_graph(lines({"graph: {domain_id: 1000}", "components: []"}), "g.yaml");
                  }),
                  "g.yaml:1:20: domain_id must be in 0..232");
  EXPECT_CONTAINS(
      error_of([] {
        parse_graph(lines({"topics:", "  /x: {depth: 100000000}", "components: []"}), "g.yaml");
      }),
      "g.yaml:2:15: depth must be at most 100000");
}

TEST(Remaps, AMisspeltPortIsAnErrorAtItsKey) {
  const std::string what =
      host_error(lines({"components:", "  - name: counter", "    type: engrais::DemoCounter",
                        "    remap: {cuont: /demo/count}"}));
  EXPECT_CONTAINS(what,
                  "g.yaml:4:13: component 'counter': remap of unknown port 'cuont' (ports: count)");
}

TEST(Remaps, ARepeatedPortIsAnError) {
  EXPECT_CONTAINS(error_of([] {
                    parse_graph(
                        lines({"components:", "  - name: counter", "    type: engrais::DemoCounter",
                               "    remap: {count: /a, count: /b}"}),
                        "g.yaml");
                  }),
                  "g.yaml:4:24: remap port 'count' of 'counter' given twice");
}

TEST(Remaps, TheCheckRunsForEveryHostOfASplitGraph) {
  // --check and --host build the other hosts' components on a scratch bus: a typo there must
  // surface on every board, not only on the one that runs the component.
  const std::string text =
      lines({"hosts: [a, b]",
             "components:", "  - {name: c, type: engrais::DemoCounter, host: a, remap: {cont: /x}}",
             "  - {name: d, type: engrais::DemoChecker, host: b}"});
  EXPECT_CONTAINS(error_of([&] { check_graph(parse_graph(text, "g.yaml"), true); }),
                  "remap of unknown port 'cont'");
}

TEST(GraphText, BytesThatAreNotUtf8AreALocatedError) {
  EXPECT_CONTAINS(error_of([] { parse_graph("graph: {name: a\xFF}\ncomponents: []\n", "g.yaml"); }),
                  "g.yaml:1:16: not UTF-8 text (byte 0xFF)");
  EXPECT_CONTAINS(error_of([] { parse_graph("components: []\n# \xED\xA0\x80\n", "g.yaml"); }),
                  "g.yaml:2:3: not UTF-8 text (byte 0xED)");  // a surrogate
  EXPECT_NO_THROW(
      parse_graph("graph: {name: \"champ \xC3\xA0 Angers\"}\ncomponents: []\n", "g.yaml"));
  EXPECT_CONTAINS(error_of([] {
                    parse_graph(std::string("graph: {name: a\0b}\ncomponents: []\n", 34), "g.yaml");
                  }),
                  "g.yaml:1:16: a control character (byte 0x00)");
}

TEST(GraphText, AWrittenGraphLoadsToTheSameGraph) {
  for (const char* name : {"demo", "sim", "robot"}) {
    const GraphSpec first =
        load_graph(std::string(ENGRAIS_SOURCE_TREE) + "/launch_cfg/" + name + ".yaml");
    const GraphSpec second = parse_graph(write_graph(first), "written.yaml");
    std::string why;
    EXPECT_TRUE(same_graph(first, second, &why)) << name << ": " << why;
    GraphSpec changed = second;
    changed.components.back().remaps["extra"] = "/extra";
    EXPECT_FALSE(same_graph(first, changed));
  }
}

TEST(GraphText, AListOrMapAsAKeyIsALocatedError) {
  // Found by fuzz/graph_fuzz.cpp: yaml-cpp's own conversion exception escaped the loader.
  EXPECT_CONTAINS(error_of([] { parse_graph("? [a, b]\n: 1\ncomponents: []\n", "g.yaml"); }),
                  "g.yaml:1:3: a key must be a plain name");
  EXPECT_CONTAINS(error_of([] {
                    parse_graph("topics:\n  ? {x: 1}\n  : {depth: 1}\ncomponents: []\n", "g.yaml");
                  }),
                  "g.yaml:2:5: a key must be a plain name");
  EXPECT_CONTAINS(
      host_error(lines({"components:", "  - name: counter", "    type: engrais::DemoCounter",
                        "    parameters: {[1, 2]: 3}"})),
      "g.yaml:4:18: component 'counter': a parameter name must be a plain name");
}

class ManualClock : public Clock {
 public:
  Time now() const override { return t; }
  Time t{};
};

TEST(RepeatLimitedLog, AFloodOfOneLineIsWrittenOnceThenSummarised) {
  ManualClock clock;
  auto sink = std::make_shared<MemorySink>();
  Logger logger("bridge", &clock, sink);
  RepeatLimitedLog log(logger, clock, std::chrono::seconds(10));
  for (int i = 0; i < 2000; ++i) {  // every 5 ms for 10 s
    log.warn("wheel stopped: heartbeat silent");
    log.flush();
    clock.t += std::chrono::milliseconds(5);
  }
  log.flush();
  auto e = sink->entries();
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].text, "wheel stopped: heartbeat silent");
  EXPECT_EQ(e[0].level, LogLevel::kWarn);
  EXPECT_EQ(e[1].text, "wheel stopped: heartbeat silent (repeated 1999 times in the last 10.0 s)");

  // Another line is news at once; after a quiet window the first line is news again.
  log.info("wheel released");
  clock.t += std::chrono::seconds(30);
  log.flush();
  log.warn("wheel stopped: heartbeat silent");
  e = sink->entries();
  ASSERT_EQ(e.size(), 4u);
  EXPECT_EQ(e[2].text, "wheel released");
  EXPECT_EQ(e[3].text, "wheel stopped: heartbeat silent");
}

}  // namespace
}  // namespace engrais::composition
