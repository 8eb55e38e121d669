// Parameter blocks: typed reads, required keys, nested blocks and the unknown-key check.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include "error_of.hpp"

#include "engrais/composition/error.hpp"
#include "engrais/composition/parameters.hpp"

namespace engrais::composition {
namespace {

// The block sits at line 2 of "p.yaml", as it would under a component.
Parameters block(const std::string& body) {
  static std::vector<YAML::Node> keep;  // Parameters shares the node; keep the documents alive
  keep.push_back(YAML::Load("params:\n" + body));
  return Parameters(keep.back()["params"], "p.yaml", "component 'filter'");
}

using engrais::composition::test_support::error_of;

TEST(Parameters, TypedReadsAndFallbacks) {
  const auto p = block(
      "  gain: 2.5\n  count: 7\n  big: 18446744073709551615\n  on: true\n  name: front\n"
      "  list: [1, 2.5]\n  names: [a, b]\n");
  EXPECT_DOUBLE_EQ(p.get<double>("gain", 0), 2.5);
  EXPECT_EQ(p.get<int>("count", 0), 7);
  EXPECT_EQ(p.get<std::int64_t>("count", 0), 7);
  EXPECT_EQ(p.get<std::uint64_t>("big", 0), 18446744073709551615ULL);
  EXPECT_TRUE(p.get<bool>("on", false));
  EXPECT_EQ(p.get<std::string>("name", ""), "front");
  EXPECT_EQ(p.get<std::vector<double>>("list", {}), (std::vector<double>{1, 2.5}));
  EXPECT_EQ(p.get<std::vector<std::string>>("names", {}), (std::vector<std::string>{"a", "b"}));
  EXPECT_DOUBLE_EQ(p.get<double>("absent", 9.0), 9.0);
  EXPECT_NO_THROW(p.check_all_used());
}

TEST(Parameters, UnknownKeyNamesFileLineAndTheKnownKeys) {
  const auto p = block("  gain: 2.5\n  gian: 3\n");
  p.get<double>("gain", 1.0);
  p.get<int>("window", 5);
  const std::string what = error_of([&] { p.check_all_used(); });
  EXPECT_NE(what.find("p.yaml:3:3: component 'filter': unknown parameter 'gian'"),
            std::string::npos)
      << what;
  EXPECT_NE(what.find("known: gain, window"), std::string::npos) << what;
}

TEST(Parameters, UnknownKeyOfAComponentWithoutParameters) {
  const auto p = block("  anything: 1\n");
  const std::string what = error_of([&] { p.check_all_used(); });
  EXPECT_NE(what.find("takes no parameters"), std::string::npos) << what;
}

TEST(Parameters, MissingRequired) {
  const auto p = block("  other: 1\n");
  std::string what = error_of([&] { p.require<double>("gain"); });
  EXPECT_NE(what.find("p.yaml:2:3: component 'filter': missing required parameter 'gain'"),
            std::string::npos)
      << what;
  EXPECT_DOUBLE_EQ(block("  gain: 4\n").require<double>("gain"), 4.0);
  // A key without a value is no value, not a silent zero.
  what = error_of([&] { block("  gain:\n").require<double>("gain"); });
  EXPECT_NE(what.find("p.yaml:2:3: component 'filter': parameter 'gain': required, but given no "
                      "value"),
            std::string::npos)
      << what;
}

TEST(Parameters, WrongTypeNamesExpectedAndGot) {
  const auto p = block(
      "  count: 3.5\n  on: maybe\n  gain: fast\n  list: 4\n  name: [a]\n"
      "  n: -2\n");
  std::string what = error_of([&] { p.get<int>("count", 0); });
  EXPECT_NE(what.find("p.yaml:2:10: component 'filter': parameter 'count': expected an integer, "
                      "got '3.5'"),
            std::string::npos)
      << what;
  what = error_of([&] { p.get<bool>("on", false); });
  EXPECT_NE(what.find("expected a boolean, got 'maybe'"), std::string::npos) << what;
  what = error_of([&] { p.get<double>("gain", 0); });
  EXPECT_NE(what.find("p.yaml:4:"), std::string::npos) << what;
  EXPECT_NE(what.find("expected a number, got 'fast'"), std::string::npos) << what;
  what = error_of([&] { p.get<std::vector<double>>("list", {}); });
  EXPECT_NE(what.find("expected a list of numbers"), std::string::npos) << what;
  what = error_of([&] { p.get<std::string>("name", ""); });
  EXPECT_NE(what.find("expected a string"), std::string::npos) << what;
  what = error_of([&] { p.get<std::uint64_t>("n", 0); });
  EXPECT_NE(what.find("must be non-negative"), std::string::npos) << what;
}

TEST(Parameters, NestedChildBlocks) {
  const auto p = block("  lidar:\n    range: 12\n    rnage: 3\n  gain: 1\n");
  p.get<double>("gain", 0);
  const Parameters lidar = p.child("lidar");
  EXPECT_DOUBLE_EQ(lidar.get<double>("range", 0), 12.0);
  EXPECT_EQ(lidar.where(), "component 'filter' > lidar");
  std::string what = error_of([&] { p.check_all_used(); });
  EXPECT_NE(what.find("p.yaml:4:5: component 'filter' > lidar: unknown parameter 'rnage' "
                      "(known: range)"),
            std::string::npos)
      << what;
  // An absent child is an empty block; a scalar where a block belongs is an error.
  EXPECT_TRUE(p.child("absent").keys().empty());
  what = error_of([&] { p.child("gain"); });
  EXPECT_NE(what.find("parameter 'gain': expected a map"), std::string::npos) << what;
}

TEST(Parameters, CheckFailsWithTheKeysLocation) {
  const auto p = block("  gain: -1\n");
  const double gain = p.get<double>("gain", 1.0);
  EXPECT_NO_THROW(p.check(gain < 0, "gain", "unused"));
  const std::string what = error_of([&] { p.check(gain > 0, "gain", "must be positive"); });
  EXPECT_EQ(what, "p.yaml:2:9: component 'filter': parameter 'gain': must be positive");
}

TEST(Parameters, BlockMustBeAMap) {
  const YAML::Node node = YAML::Load("params: [1, 2]");
  EXPECT_THROW(Parameters(node["params"], "p.yaml", "component 'x'"), GraphError);
  EXPECT_NO_THROW(Parameters(YAML::Node(), "p.yaml", "component 'x'").check_all_used());
}

}  // namespace
}  // namespace engrais::composition
