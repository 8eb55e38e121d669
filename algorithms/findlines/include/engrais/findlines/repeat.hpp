// The real robot's mode (docs/design/findlines.md, section 8): findlines runs again and again on
// the same scan until a fraction of the scan period is used, and every run's lines are published.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "engrais/findlines/line_extractor.hpp"

namespace engrais::findlines {

// Returns the current time in nanoseconds; injected so that tests need no real clock.
using NanosecondClock = std::function<std::int64_t()>;

struct RepeatOptions {
  std::int64_t period_ns = 25'000'000;  // 40 Hz scans
  double budget_fraction = 0.7;         // the original code's 70 %
  std::size_t max_runs = 1000;          // bound in case the clock does not advance

  void validate() const;  // throws std::invalid_argument naming the field
};

// Runs `extractor` at least once, then again while the time since the start is below
// budget_fraction * period_ns, and returns each run's result in order. The period is given,
// not measured from the previous callback, so the first scan gets its full budget too.
std::vector<Result> extract_within_budget(LineExtractor& extractor,
                                          std::span<const geometry::Point2> points,
                                          const RepeatOptions& options, const NanosecondClock& now);

// A NanosecondClock on std::chrono::steady_clock, for the robot.
NanosecondClock steady_nanosecond_clock();

}  // namespace engrais::findlines
