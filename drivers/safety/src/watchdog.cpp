#include "engrais/safety/watchdog.hpp"

#include <cstdio>

namespace engrais::safety {

namespace {
std::string seconds(Duration d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f s", std::chrono::duration<double>(d).count());
  return buf;
}
}  // namespace

void HeartbeatWatchdog::on_heartbeat(Time now, const std::string& sender, bool emergency) {
  senders_[sender] = {now, emergency};
  if (!last_any_ || now > *last_any_) last_any_ = now;
}

HeartbeatWatchdog::Verdict HeartbeatWatchdog::judge(Time now) const {
  for (const auto& [name, s] : senders_) {
    if (s.emergency) {
      const std::string why = "emergency reported by '" + name + "'";
      return {why, why};
    }
  }
  if (!last_any_) return {"no heartbeat received yet", "no heartbeat received yet"};
  if (now - *last_any_ > timeout_) {
    return {"heartbeat silent", "heartbeat silent for " + seconds(now - *last_any_) + " (limit " +
                                    seconds(timeout_) + ")"};
  }
  return {};
}

std::string HeartbeatWatchdog::reason(Time now) const {
  return judge(now).reason;
}

std::string HeartbeatWatchdog::cause(Time now) const {
  return judge(now).cause;
}

void CommandHold::set(Time now, double value) {
  value_ = value;
  last_ = now;
}

bool PeriodicSchedule::due(Time now) {
  if (!next_) {
    next_ = now + period_;
    return true;
  }
  if (now < *next_) return false;
  *next_ += period_;
  if (*next_ <= now) *next_ = now + period_;
  return true;
}

}  // namespace engrais::safety
