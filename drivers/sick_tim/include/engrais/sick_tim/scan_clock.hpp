// Tells a scan that was held up on its way (a stalled link, a parser waiting on a corrupted
// length) from a fresh one, by mapping the scanner's own clock (microseconds since its start-up,
// 32 bits, in every LMDscandata) onto the host's. Stamping every scan with the time it was read
// would give a burst of old scans the current time; instead each scan is stamped with the time it
// would have arrived with the smallest delay seen so far, and a scan that arrived more than one
// scan period later than that is stale and must be dropped.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>

namespace engrais::sick_tim {

class ScanClock {
 public:
  using Time = std::chrono::nanoseconds;  // host clock
  using Duration = std::chrono::nanoseconds;

  struct Verdict {
    Time stamp;    // host time the scan would have arrived at with the least delay seen
    Duration age;  // how much later than that it arrived (0 for the least delayed scan)
    bool stale;    // age above one scan period
  };

  // `device_us`: the telegram's time since start-up; `period`: the scan period.
  Verdict on_scan(Time host_now, std::uint32_t device_us, Duration period);
  // After a reconnection the scanner may have restarted: start over.
  void reset() { *this = ScanClock(); }

 private:
  std::optional<std::uint32_t> last_device_us_;
  std::int64_t device_ns_ = 0;      // unwrapped scanner time
  std::optional<Duration> offset_;  // least (host - scanner) seen, creeping up (see .cpp)
  Time offset_updated_{};
  std::optional<Time> stale_since_;
};

}  // namespace engrais::sick_tim
