#include "engrais/sick_tim/scan_clock.hpp"

#include <algorithm>

namespace engrais::sick_tim {

namespace {
// The least-delay offset may rise this much per second of host time, so that a scanner whose
// crystal runs slower than the host's (up to 1000 ppm) does not make fresh scans look ever older.
constexpr double kCreepPerSecond = 1e-3;
// A scanner clock that steps back, or forward by more than this, has restarted.
constexpr std::int64_t kMaxForwardStepNs = 60'000'000'000;
// Scans stale for this long in a row mean the delay itself has changed for good (another network
// path), not a held-up burst: the mapping starts over.
constexpr ScanClock::Duration kStaleResetAfter = std::chrono::seconds(1);
}  // namespace

ScanClock::Verdict ScanClock::on_scan(Time host_now, std::uint32_t device_us, Duration period) {
  if (last_device_us_) {
    // Modular difference: the 32-bit microsecond counter wraps every 71.6 minutes.
    const auto step = static_cast<std::int32_t>(device_us - *last_device_us_);
    const std::int64_t step_ns = std::int64_t{step} * 1000;
    if (step < 0 || step_ns > kMaxForwardStepNs) {
      reset();
    } else {
      device_ns_ += step_ns;
    }
  }
  last_device_us_ = device_us;
  const Duration observed = host_now - Duration(device_ns_);
  if (!offset_) {
    offset_ = observed;
  } else {
    const auto creep = std::chrono::duration_cast<Duration>(std::chrono::duration<double>(
        kCreepPerSecond * std::chrono::duration<double>(host_now - offset_updated_).count()));
    offset_ = std::min(observed, *offset_ + std::max(creep, Duration{0}));
  }
  offset_updated_ = host_now;
  Verdict v{*offset_ + Duration(device_ns_), observed - *offset_, false};
  v.stale = v.age > period;
  if (!v.stale) {
    stale_since_.reset();
  } else if (!stale_since_) {
    stale_since_ = host_now;
  } else if (host_now - *stale_since_ > kStaleResetAfter) {
    const std::uint32_t keep = device_us;
    reset();
    return on_scan(host_now, keep, period);
  }
  return v;
}

}  // namespace engrais::sick_tim
