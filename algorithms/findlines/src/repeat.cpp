#include "engrais/findlines/repeat.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace engrais::findlines {

void RepeatOptions::validate() const {
  if (period_ns <= 0) throw std::invalid_argument("findlines repeat: period_ns must be > 0");
  if (!(std::isfinite(budget_fraction) && budget_fraction > 0.0 && budget_fraction <= 1.0)) {
    throw std::invalid_argument("findlines repeat: budget_fraction must be in (0, 1]");
  }
  if (max_runs == 0) throw std::invalid_argument("findlines repeat: max_runs must be >= 1");
}

std::vector<Result> extract_within_budget(LineExtractor& extractor,
                                          std::span<const geometry::Point2> points,
                                          const RepeatOptions& options,
                                          const NanosecondClock& now) {
  options.validate();
  if (!now) throw std::invalid_argument("findlines repeat: no clock given");
  const auto budget =
      static_cast<std::int64_t>(options.budget_fraction * static_cast<double>(options.period_ns));
  const std::int64_t start = now();
  std::vector<Result> results;
  do {
    results.push_back(extractor.extract(points));
  } while (results.size() < options.max_runs && now() - start < budget);
  return results;
}

NanosecondClock steady_nanosecond_clock() {
  return [] {
    return static_cast<std::int64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                         std::chrono::steady_clock::now().time_since_epoch())
                                         .count());
  };
}

}  // namespace engrais::findlines
