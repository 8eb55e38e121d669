// The real robot's mode (rerun on one scan within a share of its period), with an injected
// clock. The budget comes from the given period, so the first scan is repeated too (an earlier
// implementation measured it from the previous callback and skipped the first).
#include <gtest/gtest.h>

#include <cstdint>

#include "engrais/findlines/repeat.hpp"

using namespace engrais::findlines;

namespace {

class CountingExtractor final : public LineExtractor {
 public:
  std::string_view name() const override { return "counting"; }
  Result extract(std::span<const engrais::geometry::Point2> points) override {
    ++calls;
    Result r;
    r.input_points = points.size();
    r.energy = static_cast<double>(calls);
    return r;
  }
  void reset() override {}
  int calls = 0;
};

}  // namespace

TEST(ExtractWithinBudget, RepeatsUntilSeventyPercentOfThePeriod) {
  CountingExtractor ex;
  std::int64_t t = 0;
  const NanosecondClock clock = [&t] {
    const std::int64_t now = t;
    t += 3'000'000;  // every look at the clock costs 3 ms
    return now;
  };
  RepeatOptions opt;  // 25 ms, 70 % -> 17.5 ms
  const engrais::geometry::PointSet pts(5);
  const auto results = extract_within_budget(ex, pts, opt, clock);
  // Start at 0; after run k the clock reads 3k ms: stop at the first k with 3k >= 17.5.
  ASSERT_EQ(results.size(), 6U);
  EXPECT_EQ(ex.calls, 6);
  for (std::size_t i = 0; i < results.size(); ++i) {
    EXPECT_EQ(results[i].energy, static_cast<double>(i + 1));
    EXPECT_EQ(results[i].input_points, 5U);
  }
}

TEST(ExtractWithinBudget, AlwaysRunsOnceAndIsBoundedWhenTheClockStops) {
  CountingExtractor ex;
  std::int64_t t = 0;
  const NanosecondClock late = [&t] { return (t += 100'000'000) - 100'000'000; };
  EXPECT_EQ(extract_within_budget(ex, {}, RepeatOptions{}, late).size(), 1U);

  RepeatOptions opt;
  opt.max_runs = 7;
  const NanosecondClock frozen = [] { return std::int64_t{42}; };
  EXPECT_EQ(extract_within_budget(ex, {}, opt, frozen).size(), 7U);
}

TEST(ExtractWithinBudget, ValidatesItsOptions) {
  CountingExtractor ex;
  const NanosecondClock clock = [] { return std::int64_t{0}; };
  RepeatOptions opt;
  opt.budget_fraction = 0.0;
  EXPECT_THROW(extract_within_budget(ex, {}, opt, clock), std::invalid_argument);
  opt = {};
  opt.period_ns = 0;
  EXPECT_THROW(extract_within_budget(ex, {}, opt, clock), std::invalid_argument);
  EXPECT_THROW(extract_within_budget(ex, {}, RepeatOptions{}, NanosecondClock{}),
               std::invalid_argument);
}
