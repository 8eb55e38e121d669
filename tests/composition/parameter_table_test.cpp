// The binding tables: every key read into its member, each value checked at its own key with the
// file and line, rules and an algorithm's own validation reported at the key they concern, and
// the documentation built from the same table.
#include "engrais/composition/parameter_table.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <stdexcept>

#include "error_of.hpp"

namespace engrais::composition {
namespace {

using test_support::error_of;

enum class Mode { kFast, kSlow };

struct Inner {
  double gain = 0.5;
};

struct Toy {
  double rate = 2.0;
  std::size_t count = 3;
  int offset = -1;
  bool on = true;
  std::string name = "toy";
  Mode mode = Mode::kSlow;
  std::chrono::nanoseconds period = std::chrono::milliseconds(20);
  Inner inner;
  double lo = 0.0, hi = 1.0;
};

ParameterTable<Inner> inner_table() {
  ParameterTable<Inner> t;
  t.number("gain", &Inner::gain, Range::open_closed(0, 1), "", "low-pass weight");
  return t;
}

ParameterTable<Toy> toy_table() {
  ParameterTable<Toy> t;
  t.number("rate", &Toy::rate, Range::above(0), "Hz", "how often");
  t.integer<std::size_t>("count", &Toy::count, Range::closed(1, 10), "items", "how many");
  t.integer<int>("offset", &Toy::offset, Range::any(), "", "signed");
  t.flag("on", &Toy::on, "switch");
  t.text("name", &Toy::name, "a name");
  t.choice<Mode>("mode", &Toy::mode, {{"fast", Mode::kFast}, {"slow", Mode::kSlow}}, "speed");
  t.seconds<std::chrono::nanoseconds>("period", &Toy::period, 1.0, "tick");
  t.block<Inner>("inner", &Toy::inner, inner_table(), "a nested block");
  t.number("lo", &Toy::lo, Range::any(), "m", "lower bound");
  t.number("hi", &Toy::hi, Range::any(), "m", "upper bound");
  t.rule(
      "hi", [](const Toy& s) { return s.hi >= s.lo; }, "must be >= lo");
  // An algorithm's validation: it names the field it refuses.
  t.validator(
      [](const Toy& s) {
        if (s.offset > static_cast<int>(s.count))
          throw std::invalid_argument("toy: offset must not exceed count");
      },
      "offset");
  return t;
}

Parameters block(const std::string& yaml) {
  return Parameters(YAML::Load(yaml), "p.yaml", "component 'toy'");
}

TEST(ParameterTable, ReadsEveryKeyIntoItsMember) {
  const Parameters p = block(
      "rate: 5\ncount: 7\noffset: -4\non: false\nname: abc\nmode: fast\nperiod: 0.5\n"
      "inner: {gain: 0.25}\nlo: 1\nhi: 2\n");
  const Toy t = toy_table().read(p);
  EXPECT_EQ(t.rate, 5.0);
  EXPECT_EQ(t.count, 7u);
  EXPECT_EQ(t.offset, -4);
  EXPECT_FALSE(t.on);
  EXPECT_EQ(t.name, "abc");
  EXPECT_EQ(t.mode, Mode::kFast);
  EXPECT_EQ(t.period, std::chrono::milliseconds(500));
  EXPECT_EQ(t.inner.gain, 0.25);
  EXPECT_EQ(t.hi, 2.0);
  EXPECT_NO_THROW(p.check_all_used());
}

TEST(ParameterTable, AbsentKeysKeepTheDefaults) {
  const Toy t = toy_table().read(block("{}"));
  EXPECT_EQ(t.rate, 2.0);
  EXPECT_EQ(t.count, 3u);
  EXPECT_EQ(t.mode, Mode::kSlow);
  EXPECT_EQ(t.inner.gain, 0.5);
}

TEST(ParameterTable, AValueOutOfRangeIsReportedAtItsOwnKeyAndLine) {
  EXPECT_EQ(error_of([] { (void)toy_table().read(block("rate: 1\ncount: 11\n")); }),
            "p.yaml:2:8: component 'toy': parameter 'count': must be in [1, 10] (got 11)");
  EXPECT_EQ(error_of([] { (void)toy_table().read(block("rate: 0\n")); }),
            "p.yaml:1:7: component 'toy': parameter 'rate': must be positive (got 0)");
  EXPECT_EQ(error_of([] { (void)toy_table().read(block("rate: .nan\n")); }),
            "p.yaml:1:7: component 'toy': parameter 'rate': must be positive (got nan)");
  EXPECT_EQ(error_of([] { (void)toy_table().read(block("lo: .inf\n")); }),
            "p.yaml:1:5: component 'toy': parameter 'lo': must be finite (got inf)");
  EXPECT_EQ(error_of([] { (void)toy_table().read(block("count: -1\n")); }),
            "p.yaml:1:8: component 'toy': parameter 'count': must be non-negative");
  EXPECT_EQ(error_of([] { (void)toy_table().read(block("inner:\n  gain: 2\n")); }),
            "p.yaml:2:9: component 'toy' > inner: parameter 'gain': must be in (0, 1] (got 2)");
  EXPECT_EQ(error_of([] { (void)toy_table().read(block("mode: medium\n")); }),
            "p.yaml:1:7: component 'toy': parameter 'mode': must be one of fast, slow, got "
            "'medium'");
}

TEST(ParameterTable, RulesAndValidatorsAreReportedAtTheKeyTheyConcern) {
  EXPECT_EQ(error_of([] { (void)toy_table().read(block("lo: 3\nhi: 2\n")); }),
            "p.yaml:2:5: component 'toy': parameter 'hi': must be >= lo");
  EXPECT_EQ(error_of([] { (void)toy_table().read(block("count: 2\noffset: 5\n")); }),
            "p.yaml:2:9: component 'toy': parameter 'offset': toy: offset must not exceed count");
}

TEST(ParameterTable, AValidatorMessageNamingNoKeyIsReportedAtItsFallbackKey) {
  ParameterTable<Toy> t;
  t.seconds<std::chrono::nanoseconds>("period", &Toy::period, 1.0, "tick");
  t.validator(
      [](const Toy& s) {
        if (s.period < std::chrono::milliseconds(10))
          throw std::invalid_argument("period_ns too short");
      },
      "period");
  EXPECT_EQ(error_of([&] { (void)t.read(block("period: 0.001\n")); }),
            "p.yaml:1:9: component 'toy': parameter 'period': period_ns too short");
}

TEST(ParameterTable, AKeyNoEntryReadsIsLeftForTheUnknownKeyCheck) {
  const Parameters p = block("rate: 1\nrat: 2\n");
  (void)toy_table().read(p);
  const std::string what = error_of([&] { p.check_all_used(); });
  EXPECT_NE(what.find("p.yaml:2:1: component 'toy': unknown parameter 'rat'"), std::string::npos)
      << what;
}

TEST(ParameterTable, RequiredEntriesMustBeGiven) {
  ParameterTable<Toy> t;
  t.text("name", &Toy::name, "a name");
  t.required();
  EXPECT_NE(error_of([&] { (void)t.read(block("{}")); }).find("missing required parameter 'name'"),
            std::string::npos);
  EXPECT_EQ(t.read(block("name: x")).name, "x");
  EXPECT_EQ(t.describe().at(0).default_value, "required");
}

TEST(ParameterTable, DescribesKeysTypesDefaultsRangesAndUnits) {
  const auto rows = toy_table().describe();
  ASSERT_GE(rows.size(), 10u);
  EXPECT_EQ(rows[0].key, "rate");
  EXPECT_EQ(rows[0].type, "number");
  EXPECT_EQ(rows[0].default_value, "2");
  EXPECT_EQ(rows[0].range, "> 0");
  EXPECT_EQ(rows[0].unit, "Hz");
  EXPECT_EQ(rows[1].type, "count");
  EXPECT_EQ(rows[1].range, "[1, 10]");
  EXPECT_EQ(rows[5].type, "one of: fast, slow");
  EXPECT_EQ(rows[5].default_value, "slow");
  EXPECT_EQ(rows[6].default_value, "0.02");
  EXPECT_EQ(rows[8].key, "inner.gain");
  EXPECT_EQ(rows[8].range, "(0, 1]");
  ParameterSchema schema = schema_of(toy_table());
  schema.type = "test::Toy";
  const std::string text = render_text(schema);
  EXPECT_NE(text.find("rate"), std::string::npos);
  EXPECT_NE(text.find("number = 2 Hz, > 0"), std::string::npos) << text;
  EXPECT_NE(text.find("rule: hi: must be >= lo"), std::string::npos) << text;
  const std::string markdown = render_markdown(schema);
  EXPECT_NE(markdown.find("| `inner.gain` | number | 0.5 | (0, 1] |  | low-pass weight |"),
            std::string::npos)
      << markdown;
}

TEST(ParameterTable, EffectiveValuesAreTheValuesRead) {
  const auto rows = effective_of(toy_table(), block("rate: 7.5\ninner: {gain: 0.125}\n"));
  EXPECT_EQ(rows[0].default_value, "7.5");
  EXPECT_EQ(rows[8].default_value, "0.125");
}

TEST(ParameterTable, FindsTheKeyAMessageNamesAsAWholeWord) {
  const std::vector<std::string> keys{"stop_sigma", "blind_sigma", "sigma", "x"};
  EXPECT_EQ(key_named_in("blind_sigma must be at least stop_sigma", keys), "blind_sigma");
  EXPECT_EQ(key_named_in("need sigma > 0", keys), "sigma");
  EXPECT_EQ(key_named_in("interval x inverted", keys), "x");
  EXPECT_EQ(key_named_in("max_x is wrong", keys), "");
}

TEST(ParameterTable, NumbersAreShownAsTheyReadBack) {
  EXPECT_EQ(format_number(10.0), "10");
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(3.141592653589793), "3.141592653589793");
  EXPECT_EQ(format_number(-0.5), "-0.5");
  EXPECT_EQ(Range::at_least(0).text(), ">= 0");
  EXPECT_EQ(Range::closed_open(0, 100).text(), "[0, 100)");
  EXPECT_EQ(Range::any().text(), "");
}

}  // namespace
}  // namespace engrais::composition
