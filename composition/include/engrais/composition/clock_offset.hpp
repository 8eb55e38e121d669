// How far another host's clock is from this one's, from the messages it sends. Each sample's
// delay (reception stamp on this host's clock minus the sender's source stamp on its own) is the
// transport latency, never negative, plus the offset between the clocks; so the smallest delay of
// a recent window is the offset within the smallest latency (a fraction of a millisecond on a LAN,
// against the budget of tens of milliseconds that staleness checks allow).
#pragma once

#include <cstddef>
#include <deque>
#include <optional>
#include <utility>

#include "engrais/composition/clock.hpp"

namespace engrais::composition {

//
// Samples can also arrive late for another reason: a reliable or transient-local writer replays
// its history when a reader matches, or after a link outage. Such a burst would pass for a clock
// behind, so an estimate is given only once samples have kept arriving, without a gap of more than
// `max_gap`, for a whole window: by then the window holds fresh samples too, whose smaller delays
// are the minimum.
class ClockOffsetEstimator {
 public:
  // A window of 5 s follows a clock stepped back (delays that grow) within 5 s; a clock stepped
  // forward (delays that shrink) is followed at once.
  explicit ClockOffsetEstimator(Duration window = from_seconds(5.0),
                                Duration max_gap = from_seconds(1.0))
      : window_(window), max_gap_(max_gap) {}

  void add(Time source, Time reception) {
    if (samples_ == 0 || reception - last_ > max_gap_) {
      since_ = reception;
      recent_.clear();
    }
    last_ = reception;
    const Duration delay = reception - source;
    while (!recent_.empty() && recent_.back().second >= delay) recent_.pop_back();
    recent_.emplace_back(reception, delay);
    while (recent_.front().first < reception - window_) recent_.pop_front();
    ++samples_;
  }

  // The smallest delay of the window: this host's clock minus the sender's, plus the smallest
  // latency. Nothing until samples have kept coming for a whole window (see above).
  std::optional<Duration> min_delay() const {
    if (recent_.empty() || last_ - since_ < window_) return std::nullopt;
    return recent_.front().second;
  }
  std::size_t samples() const { return samples_; }

 private:
  Duration window_;
  Duration max_gap_;
  Time since_{};  // first reception of the current run of samples without a gap
  Time last_{};
  std::deque<std::pair<Time, Duration>> recent_;  // increasing delays, by reception
  std::size_t samples_ = 0;
};

}  // namespace engrais::composition
