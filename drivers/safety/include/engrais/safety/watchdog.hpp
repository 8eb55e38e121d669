// Safety logic of the real robot (heartbeat silence and emergency stop the wheels), as plain
// classes on a caller-supplied clock.
#pragma once

#include <chrono>
#include <map>
#include <optional>
#include <string>

namespace engrais::safety {

using Time = std::chrono::nanoseconds;  // any monotonic epoch; the graph clock in the components
using Duration = std::chrono::nanoseconds;

// Decides whether the heartbeat allows motion. Several nodes may send heartbeats (the central
// node, a teleop node): motion is allowed only while some heartbeat is fresher than the timeout
// and no sender is in emergency. A sender's emergency holds until that same sender reports
// "no emergency" again, even if it then goes silent, so a teleop that latches an emergency and
// crashes cannot release the robot by timing out.
class HeartbeatWatchdog {
 public:
  explicit HeartbeatWatchdog(Duration timeout = std::chrono::milliseconds(500))
      : timeout_(timeout) {}

  void on_heartbeat(Time now, const std::string& sender, bool emergency);
  bool motion_allowed(Time now) const { return reason(now).empty(); }
  // Empty when motion is allowed, otherwise why not (for logs), with the silence's length.
  std::string reason(Time now) const;
  // The same state without the figures that grow while it lasts ("heartbeat silent"): it changes
  // only when the state does, so a log keyed on it writes a state change once.
  std::string cause(Time now) const;
  Duration timeout() const { return timeout_; }

 private:
  struct Sender {
    Time last;
    bool emergency;
  };
  struct Verdict {
    std::string cause;
    std::string reason;
  };
  Verdict judge(Time now) const;
  Duration timeout_;
  std::map<std::string, Sender> senders_;
  std::optional<Time> last_any_;
};

// Zero-order hold of a set point with a staleness limit: the last value is held until a newer one
// arrives, and falls back to zero when none arrived for `timeout`.
class CommandHold {
 public:
  explicit CommandHold(Duration timeout) : timeout_(timeout) {}
  void set(Time now, double value);
  double value(Time now) const { return fresh(now) ? value_ : 0.0; }
  bool fresh(Time now) const { return last_ && now - *last_ <= timeout_; }
  bool ever_set() const { return last_.has_value(); }

 private:
  Duration timeout_;
  double value_ = 0.0;
  std::optional<Time> last_;
};

// Fires at most once per call, every `period`, on a clock sampled by the caller. A late call does
// not cause a burst of catch-up firings: the next deadline is re-anchored one period later.
class PeriodicSchedule {
 public:
  explicit PeriodicSchedule(Duration period) : period_(period) {}
  bool due(Time now);
  Duration period() const { return period_; }
  // Time left before the next firing; zero when due or not started.
  Duration remaining(Time now) const { return next_ && *next_ > now ? *next_ - now : Duration{0}; }

 private:
  Duration period_;
  std::optional<Time> next_;
};

}  // namespace engrais::safety
