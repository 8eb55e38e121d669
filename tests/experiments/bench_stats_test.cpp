#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engrais/experiments/bench_paper.hpp"
#include "engrais/experiments/bench_progress.hpp"
#include "engrais/experiments/bench_stats.hpp"
#include "engrais/statistics/log_histogram.hpp"
#include "engrais/statistics/percentile.hpp"

namespace ex = engrais::experiments;

TEST(Wilson, KnownValues) {
  // 8/10: the textbook Wilson 95 % interval is [0.490, 0.943].
  auto ci = ex::wilson_interval(8, 10);
  EXPECT_NEAR(ci.low, 0.4902, 1e-3);
  EXPECT_NEAR(ci.high, 0.9433, 1e-3);
  // All successes: upper bound 1, lower bound n / (n + z^2).
  ci = ex::wilson_interval(5, 5);
  EXPECT_DOUBLE_EQ(ci.high, 1.0);
  EXPECT_NEAR(ci.low, 5.0 / (5.0 + 1.959963984540054 * 1.959963984540054), 1e-12);
  ci = ex::wilson_interval(0, 20);
  EXPECT_DOUBLE_EQ(ci.low, 0.0);
  EXPECT_NEAR(ci.high, 0.1611, 1e-3);
  ci = ex::wilson_interval(0, 0);
  EXPECT_DOUBLE_EQ(ci.low, 0.0);
  EXPECT_DOUBLE_EQ(ci.high, 1.0);
  // Symmetric around 1/2 and narrowing with n.
  const auto a = ex::wilson_interval(10, 20), b = ex::wilson_interval(100, 200);
  EXPECT_NEAR(a.low + a.high, 1.0, 1e-12);
  EXPECT_LT(b.high - b.low, a.high - a.low);
}

TEST(Percentile, Interpolates) {
  EXPECT_TRUE(std::isnan(ex::percentile({}, 0.5)));
  EXPECT_DOUBLE_EQ(ex::percentile({3, 1, 2}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(ex::percentile({1, 2, 3, 4}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(ex::percentile({1, 2, 3, 4}, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(ex::percentile({5}, 0.99), 5.0);
}

TEST(PowerLaw, RecoversExactLaw) {
  std::vector<std::pair<double, double>> samples;
  for (double n = 5; n <= 300; n += 5) samples.emplace_back(n, 0.002 * std::pow(n, 1.7));
  const auto fit = ex::fit_power_law(samples);
  ASSERT_TRUE(fit.ok());
  EXPECT_NEAR(fit.k, 1.7, 1e-9);
  EXPECT_NEAR(fit.c, 0.002, 1e-9);
  EXPECT_NEAR(fit.r2, 1.0, 1e-9);
  EXPECT_EQ(fit.samples, samples.size());
}

TEST(PowerLaw, NoisyLinearAndMerge) {
  std::mt19937_64 rng(3);
  std::lognormal_distribution<double> noise(0.0, 0.2);
  ex::LogLogAccumulator low, high, all;
  for (int i = 0; i < 4000; ++i) {
    const double n = 10 + i % 200;
    const double t = 0.05 * n * noise(rng);
    (n < 100 ? low : high).add(n, t);
    all.add(n, t);
  }
  ex::LogLogAccumulator merged = low;
  merged.merge(high);
  EXPECT_EQ(merged.count(), 4000U);
  EXPECT_NEAR(merged.fit().k, all.fit().k, 1e-9);
  EXPECT_NEAR(all.fit().k, 1.0, 0.05);
  EXPECT_GT(all.fit().r2, 0.5);
}

TEST(PowerLaw, DegenerateInputs) {
  EXPECT_FALSE(ex::fit_power_law({}).ok());
  EXPECT_FALSE(ex::fit_power_law({{10, 1.0}}).ok());
  EXPECT_FALSE(ex::fit_power_law({{10, 1.0}, {10, 2.0}, {10, 3.0}}).ok());  // one n only
  // Non-positive points or times have no logarithm and are skipped.
  const auto fit = ex::fit_power_law({{0, 1.0}, {-1, 1.0}, {4, 0.0}, {2, 4.0}, {4, 16.0}});
  ASSERT_TRUE(fit.ok());
  EXPECT_EQ(fit.samples, 2U);
  EXPECT_NEAR(fit.k, 2.0, 1e-12);
}

TEST(Paper, Figures) {
  using ex::PaperTable;
  EXPECT_DOUBLE_EQ(*ex::paper_value(PaperTable::kSuccess, "pearl", "engrais2"), 0.6);
  EXPECT_DOUBLE_EQ(*ex::paper_value(PaperTable::kSuccess, "rgoppn", "average"), 0.95);
  EXPECT_DOUBLE_EQ(*ex::paper_value(PaperTable::kMse, "rgoppni", "average"), 0.2);
  EXPECT_DOUBLE_EQ(*ex::paper_value(PaperTable::kMse, "pearl", "engrais1"), 5.93e-5);
  EXPECT_DOUBLE_EQ(*ex::paper_value(PaperTable::kPoints, "ruby-genetic", "engrais3"), 124.53);
  EXPECT_DOUBLE_EQ(*ex::paper_value(PaperTable::kTimeMs, "ruby", "engrais2"), 21.15);
  EXPECT_DOUBLE_EQ(*ex::paper_value(PaperTable::kTimePer100Ms, "rgoppni", "engrais4"), 8.58);
  EXPECT_FALSE(ex::paper_value(PaperTable::kSuccess, "pearl", "myfield").has_value());
  EXPECT_FALSE(ex::paper_value(PaperTable::kSuccess, "quartz", "engrais1").has_value());
  EXPECT_EQ(ex::paper_label("ruby-genetic"), "RG");
  EXPECT_EQ(ex::paper_label("other"), "other");
  // Time per 100 points is time / points * 100 in the paper (Pearl, engrais1: 4.09 / 90.8).
  EXPECT_NEAR(*ex::paper_value(PaperTable::kTimeMs, "pearl", "engrais1") /
                  *ex::paper_value(PaperTable::kPoints, "pearl", "engrais1") * 100,
              *ex::paper_value(PaperTable::kTimePer100Ms, "pearl", "engrais1"), 0.01);
}

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(ex::format_duration(0), "0:00");
  EXPECT_EQ(ex::format_duration(65.4), "1:05");
  EXPECT_EQ(ex::format_duration(3723), "1:02:03");
  EXPECT_EQ(ex::format_duration(-1), "?");
}

// One definition: the histogram's percentile is statistics::percentile of its samples, each
// moved to its bin's centre (what a one-sample histogram returns), interpolation included.
TEST(LogHistogram, PercentileIsTheExactOneOfTheBinnedSamples) {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> time(std::log(2e-4), 0.6);
  engrais::statistics::LogHistogram h(1e-7, 10.0, 0.01);
  std::vector<double> binned;
  for (int i = 0; i < 1001; ++i) {
    const double t = time(rng);
    h.add(t);
    engrais::statistics::LogHistogram one(1e-7, 10.0, 0.01);
    one.add(t);
    binned.push_back(one.percentile(0.5));
  }
  for (const double q : {0.0, 0.25, 0.5, 0.9, 0.99, 0.999, 1.0}) {
    EXPECT_DOUBLE_EQ(h.percentile(q), engrais::statistics::percentile(binned, q)) << "q " << q;
  }
  // Two samples: the median lies halfway between their bins, as the exact percentile's does.
  engrais::statistics::LogHistogram two(1e-3, 1.0, 0.01);
  two.add(0.01);
  two.add(0.1);
  EXPECT_NEAR(two.percentile(0.5), 0.5 * (two.percentile(0.0) + two.percentile(1.0)), 1e-15);
}

// engrais-sim's findlines median and p99 over hours of scans, without keeping each scan's time:
// within half a 1 % bin of the exact percentile of the same samples.
TEST(LogHistogram, PercentilesWithinHalfABinOfTheExactOnes) {
  std::mt19937_64 rng(5);
  std::lognormal_distribution<double> time(std::log(2e-4), 0.6);
  engrais::statistics::LogHistogram h(1e-7, 10.0, 0.01);
  std::vector<double> all;
  for (int i = 0; i < 20000; ++i) {
    all.push_back(time(rng));
    h.add(all.back());
  }
  EXPECT_EQ(h.count(), 20000u);
  for (const double q : {0.0, 0.1, 0.5, 0.9, 0.99, 1.0}) {
    const double exact = engrais::statistics::percentile(all, q);
    EXPECT_NEAR(h.percentile(q) / exact, 1.0, 0.006) << "q " << q;
  }
  // Out of range values land in the end bins, an empty histogram has no percentile.
  engrais::statistics::LogHistogram edges(1e-3, 1.0, 0.01);
  edges.add(0.0);
  edges.add(-1.0);
  edges.add(50.0);
  EXPECT_NEAR(edges.percentile(0.0), 1e-3, 1e-5);
  EXPECT_NEAR(edges.percentile(1.0), 1.0, 0.02);
  EXPECT_TRUE(std::isnan(engrais::statistics::LogHistogram(1e-3, 1.0, 0.01).percentile(0.5)));
  EXPECT_THROW(engrais::statistics::LogHistogram(0.0, 1.0, 0.01), std::invalid_argument);
}
