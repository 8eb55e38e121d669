// A log in front of a Logger for lines that may repeat at a high rate (a link that fails at every
// poll, a flood of bad frames): the first occurrence of a line is written at once, identical lines
// within the next `window` are only counted, and when the window closes one line says how many
// there were. A line that keeps coming thus costs one log line per window instead of one per call.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <string>

#include "engrais/composition/clock.hpp"
#include "engrais/composition/logger.hpp"

namespace engrais::composition {

class RepeatLimitedLog {
 public:
  RepeatLimitedLog(const Logger& logger, const Clock& clock,
                   Duration window = std::chrono::seconds(10))
      : logger_(&logger), clock_(&clock), window_(window) {}

  void log(LogLevel level, const std::string& text);
  void warn(const std::string& text) { log(LogLevel::kWarn, text); }
  void info(const std::string& text) { log(LogLevel::kInfo, text); }
  // Writes the count of every line whose window has closed; call it now and then (every tick)
  // so a burst that has stopped is still summarised.
  void flush();

 private:
  struct Seen {
    LogLevel level;
    Time window_start;
    std::uint64_t repeats = 0;
  };
  const Logger* logger_;
  const Clock* clock_;
  Duration window_;
  std::map<std::string, Seen> seen_;
};

}  // namespace engrais::composition
