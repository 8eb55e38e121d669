// Progress of a grid: a redrawn bar (runs done/total, elapsed, ETA) on a terminal, one plain line
// per finished run otherwise (logs, CI). The ETA weighs runs by their estimated cost, since the
// slow Pearl/Ruby runs go first and a count-based estimate would be far too pessimistic.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>

#include "engrais/experiments/bench_grid.hpp"

namespace engrais::experiments {

// "1:02:03" or "4:05".
std::string format_duration(double seconds);

class Progress {
 public:
  // `total_cost`: sum of the jobs' costs. With `bar`, a thread redraws the bar once a second.
  Progress(std::size_t total, double total_cost, bool bar, std::FILE* out = stderr);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void finished(const BenchJob& job, const RunRecord& record, std::size_t done);
  void close();  // final redraw and newline; idempotent

  double elapsed() const;
  // Estimated seconds left, or a negative number when nothing is known yet.
  double eta() const;

 private:
  void draw_locked();

  std::size_t total_;
  double total_cost_;
  bool bar_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::size_t done_ = 0;
  double done_cost_ = 0.0;
  bool closed_ = false;
  std::thread ticker_;
};

}  // namespace engrais::experiments
