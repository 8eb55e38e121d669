#include "engrais/composition/logger.hpp"

#include <cstdio>

namespace engrais::composition {

std::string_view to_string(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug:
      return "DEBUG";
    case LogLevel::kInfo:
      return "INFO";
    case LogLevel::kWarn:
      return "WARN";
    case LogLevel::kError:
      return "ERROR";
  }
  return "?";
}

void StderrSink::write(LogLevel level, Time stamp, std::string_view source, std::string_view text) {
  if (level < min_level_) return;
  std::lock_guard lock(mutex_);
  std::fprintf(stderr, "[%12.6f] %-5.*s %.*s: %.*s\n", to_seconds(stamp),
               static_cast<int>(to_string(level).size()), to_string(level).data(),
               static_cast<int>(source.size()), source.data(), static_cast<int>(text.size()),
               text.data());
}

void MemorySink::write(LogLevel level, Time stamp, std::string_view source, std::string_view text) {
  std::lock_guard lock(mutex_);
  entries_.push_back({level, stamp, std::string(source), std::string(text)});
}

std::vector<MemorySink::Entry> MemorySink::entries() const {
  std::lock_guard lock(mutex_);
  return entries_;
}

bool MemorySink::contains(std::string_view needle) const {
  std::lock_guard lock(mutex_);
  for (const auto& e : entries_) {
    if (e.text.find(needle) != std::string::npos) return true;
  }
  return false;
}

void Logger::log(LogLevel level, std::string_view text) const {
  if (sink_) sink_->write(level, clock_ ? clock_->now() : Time{0}, source_, text);
}

}  // namespace engrais::composition
