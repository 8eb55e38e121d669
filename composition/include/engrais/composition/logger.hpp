#pragma once

#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "engrais/composition/clock.hpp"

namespace engrais::composition {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3 };
std::string_view to_string(LogLevel level);

class LogSink {
 public:
  virtual ~LogSink() = default;
  virtual void write(LogLevel level, Time stamp, std::string_view source,
                     std::string_view text) = 0;
};

// Writes "[  12.345000] WARN  filter_front: text" lines to stderr; thread-safe.
class StderrSink : public LogSink {
 public:
  explicit StderrSink(LogLevel min_level = LogLevel::kInfo) : min_level_(min_level) {}
  void write(LogLevel level, Time stamp, std::string_view source, std::string_view text) override;

 private:
  LogLevel min_level_;
  std::mutex mutex_;
};

// Keeps every line; tests read it back.
class MemorySink : public LogSink {
 public:
  struct Entry {
    LogLevel level;
    Time stamp;
    std::string source;
    std::string text;
  };
  void write(LogLevel level, Time stamp, std::string_view source, std::string_view text) override;
  std::vector<Entry> entries() const;
  bool contains(std::string_view needle) const;

 private:
  mutable std::mutex mutex_;
  std::vector<Entry> entries_;
};

// A component's logger: stamps every line with the graph clock and the component's name.
class Logger {
 public:
  Logger(std::string source, const Clock* clock, std::shared_ptr<LogSink> sink)
      : source_(std::move(source)), clock_(clock), sink_(std::move(sink)) {}

  void log(LogLevel level, std::string_view text) const;
  void debug(std::string_view text) const { log(LogLevel::kDebug, text); }
  void info(std::string_view text) const { log(LogLevel::kInfo, text); }
  void warn(std::string_view text) const { log(LogLevel::kWarn, text); }
  void error(std::string_view text) const { log(LogLevel::kError, text); }

  // Stream-style helper: logger.info() << "x=" << x;  writes when the temporary dies.
  class Line {
   public:
    Line(const Logger& logger, LogLevel level) : logger_(logger), level_(level) {}
    Line(const Line&) = delete;
    Line& operator=(const Line&) = delete;
    ~Line() { logger_.log(level_, stream_.str()); }
    template <class T>
    Line& operator<<(const T& value) {
      stream_ << value;
      return *this;
    }

   private:
    const Logger& logger_;
    LogLevel level_;
    std::ostringstream stream_;
  };
  Line info() const { return Line(*this, LogLevel::kInfo); }
  Line warn() const { return Line(*this, LogLevel::kWarn); }
  Line error() const { return Line(*this, LogLevel::kError); }
  Line debug() const { return Line(*this, LogLevel::kDebug); }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
  const Clock* clock_;
  std::shared_ptr<LogSink> sink_;
};

}  // namespace engrais::composition
