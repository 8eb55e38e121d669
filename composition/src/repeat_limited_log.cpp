#include "engrais/composition/repeat_limited_log.hpp"

#include <cstdio>

namespace engrais::composition {

void RepeatLimitedLog::log(LogLevel level, const std::string& text) {
  flush();
  auto [it, first] = seen_.try_emplace(text, Seen{level, clock_->now(), 0});
  if (first) {
    logger_->log(level, text);
  } else {
    ++it->second.repeats;
  }
}

void RepeatLimitedLog::flush() {
  const Time now = clock_->now();
  for (auto it = seen_.begin(); it != seen_.end();) {
    Seen& s = it->second;
    if (now - s.window_start < window_) {
      ++it;
      continue;
    }
    if (s.repeats == 0) {  // quiet for a whole window: the next one is news again
      it = seen_.erase(it);
      continue;
    }
    char span[32];
    std::snprintf(span, sizeof span, "%.1f", to_seconds(now - s.window_start));
    logger_->log(s.level, it->first + " (repeated " + std::to_string(s.repeats) +
                              " times in the last " + span + " s)");
    s = Seen{s.level, now, 0};
    ++it;
  }
}

}  // namespace engrais::composition
