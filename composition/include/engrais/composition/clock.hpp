#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "engrais/msgs/builtin_interfaces.hpp"

namespace engrais::composition {

using Duration = std::chrono::nanoseconds;
// Time on the graph clock, counted from the clock's epoch (0 for the virtual clock, the Unix epoch
// for the steady clock so that stamps from different boards compare).
using Time = std::chrono::nanoseconds;

class Clock {
 public:
  virtual ~Clock() = default;
  virtual Time now() const = 0;
};

inline double to_seconds(Duration d) {
  return std::chrono::duration<double>(d).count();
}
// The longest duration a graph accepts. Graph time is int64 nanoseconds from an epoch that may be
// the Unix epoch (about 1.8e9 s ago), so "now + duration" must stay below 9.2e9 s as well.
inline constexpr double kMaxDurationSeconds = 1e9;

// Throws std::out_of_range for a value outside +-kMaxDurationSeconds or not finite: converting
// such a double to int64 nanoseconds would be undefined behaviour.
inline Duration from_seconds(double s) {
  if (!std::isfinite(s) || std::abs(s) > kMaxDurationSeconds) {
    char value[32];
    std::snprintf(value, sizeof value, "%g", s);
    throw std::out_of_range(std::string(value) +
                            " s is not a usable duration (finite, at most 1e9 s, about 31 years)");
  }
  return std::chrono::duration_cast<Duration>(std::chrono::duration<double>(s));
}

inline builtin_interfaces::msg::Time to_stamp(Time t) {
  builtin_interfaces::msg::Time stamp;
  const auto ns = t.count();
  auto sec = ns / 1'000'000'000;
  auto nsec = ns % 1'000'000'000;
  if (nsec < 0) {
    nsec += 1'000'000'000;
    --sec;
  }
  stamp.sec(static_cast<std::int32_t>(sec));
  stamp.nanosec(static_cast<std::uint32_t>(nsec));
  return stamp;
}

inline Time from_stamp(const builtin_interfaces::msg::Time& stamp) {
  return Time(std::int64_t{stamp.sec()} * 1'000'000'000 + std::int64_t{stamp.nanosec()});
}

}  // namespace engrais::composition
