// Small statistics for the report: Wilson score interval for success rates, percentiles, and the
// power-law fit time = c * n^k (least squares on log t against log n) for the complexity claim.
#pragma once

#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include "engrais/statistics/percentile.hpp"

namespace engrais::experiments {

struct Interval {
  double low = 0.0;
  double high = 0.0;
};

// Wilson score interval of a binomial proportion, `z` standard deviations (1.96: 95 %). Unlike the
// normal approximation it stays inside [0, 1] and is not degenerate at 0 or n successes, which is
// exactly where a 20-seed success rate often sits. n = 0 gives [0, 1].
Interval wilson_interval(std::size_t successes, std::size_t n, double z = 1.959963984540054);

using statistics::percentile;

struct PowerLawFit {
  double c = std::numeric_limits<double>::quiet_NaN();   // time at n = 1 (same unit as the input)
  double k = std::numeric_limits<double>::quiet_NaN();   // exponent
  double r2 = std::numeric_limits<double>::quiet_NaN();  // of the log-log regression
  std::size_t samples = 0;
  bool ok() const { return samples >= 2 && k == k; }
};

// Running sums of a log-log regression, so that millions of calls need no storage; samples with
// n <= 0 or t <= 0 (no logarithm) are skipped. Merging in a fixed order keeps the sums
// reproducible bit for bit.
class LogLogAccumulator {
 public:
  void add(double n, double t);
  void merge(const LogLogAccumulator& other);
  PowerLawFit fit() const;
  std::size_t count() const { return count_; }

 private:
  std::size_t count_ = 0;
  double sx_ = 0.0, sy_ = 0.0, sxx_ = 0.0, sxy_ = 0.0, syy_ = 0.0;
};

// (n, t) pairs -> fit; see LogLogAccumulator.
PowerLawFit fit_power_law(const std::vector<std::pair<double, double>>& samples);

}  // namespace engrais::experiments
