// The one percentile of the project: a run's summary.json (exact, or from a LogHistogram for a run
// too long to keep every sample), the bench's report, the transport benchmark and the DDS bridge's
// delay summary quote the same p50 and p99 of the same samples.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace engrais::statistics {

// Linear interpolation between closest ranks: the sorted values v[0..n-1] are read at position
// q * (n - 1), between the two ranks around it. q in [0, 1] (clamped); NaN for an empty input.
// Why this definition: it is continuous in q, gives the minimum at 0, the maximum at 1 and the
// usual median of an even count at 0.5, never leaves the samples' range, and it is the default of
// NumPy (numpy.percentile) and R (quantile type 7), so a reader re-checking a runs.csv or a
// summary.json with either gets the same number.
inline double percentile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (values[hi] - values[lo]) * (pos - static_cast<double>(lo));
}

}  // namespace engrais::statistics
