#include "engrais/experiments/bench_progress.hpp"

#include <cmath>

namespace engrais::experiments {

std::string format_duration(double seconds) {
  if (!(seconds >= 0.0) || !std::isfinite(seconds)) return "?";
  const auto total = static_cast<long long>(std::llround(seconds));
  const long long h = total / 3600, m = total / 60 % 60, s = total % 60;
  char text[48];
  if (h > 0)
    std::snprintf(text, sizeof text, "%lld:%02lld:%02lld", h, m, s);
  else
    std::snprintf(text, sizeof text, "%lld:%02lld", m, s);
  return text;
}

Progress::Progress(std::size_t total, double total_cost, bool bar, std::FILE* out)
    : total_(total),
      total_cost_(total_cost),
      bar_(bar),
      out_(out),
      start_(std::chrono::steady_clock::now()) {
  if (bar_) {
    std::lock_guard lock(mutex_);
    draw_locked();
    ticker_ = std::thread([this] {
      std::unique_lock lock(mutex_);
      while (!closed_) {
        wake_.wait_for(lock, std::chrono::seconds(1));
        if (!closed_) draw_locked();
      }
    });
  }
}

Progress::~Progress() {
  close();
}

double Progress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

double Progress::eta() const {
  std::lock_guard lock(mutex_);
  if (done_cost_ <= 0.0) return -1.0;
  return elapsed() * std::max(0.0, total_cost_ - done_cost_) / done_cost_;
}

void Progress::finished(const BenchJob& job, const RunRecord& r, std::size_t done) {
  std::lock_guard lock(mutex_);
  done_ = done;
  done_cost_ += job.cost;
  if (bar_) {
    if (!r.error.empty()) {
      std::fprintf(out_, "\r\033[K%s / %s / seed %llu: error: %s\n", r.algorithm.c_str(),
                   r.field.c_str(), static_cast<unsigned long long>(r.seed), r.error.c_str());
    }
    draw_locked();
    return;
  }
  const double el = elapsed();
  const double left =
      done_cost_ > 0 ? el * std::max(0.0, total_cost_ - done_cost_) / done_cost_ : -1.0;
  std::string what = r.error.empty() ? (r.success ? "SUCCESS" : "FAILURE") : "error: " + r.error;
  std::fprintf(out_,
               "[%zu/%zu] %s / %s / seed %llu: %s, lanes %zu/%zu, crushed %zu, MSE %.3g m^2, "
               "%.1f s wall (elapsed %s, ETA %s)\n",
               done, total_, r.algorithm.c_str(), r.field.c_str(),
               static_cast<unsigned long long>(r.seed), what.c_str(), r.lanes_driven, r.lane_count,
               r.crops_crushed, r.mse, r.wall_time_s, format_duration(el).c_str(),
               format_duration(left).c_str());
  std::fflush(out_);
}

void Progress::draw_locked() {
  constexpr int kWidth = 30;
  const double frac = total_ > 0 ? static_cast<double>(done_) / static_cast<double>(total_) : 1.0;
  const int filled = static_cast<int>(std::lround(frac * kWidth));
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  const double el = elapsed();
  const double left =
      done_cost_ > 0 ? el * std::max(0.0, total_cost_ - done_cost_) / done_cost_ : -1.0;
  std::fprintf(out_, "\r\033[K[%s] %zu/%zu runs  elapsed %s  ETA %s", bar.c_str(), done_, total_,
               format_duration(el).c_str(),
               done_ >= total_ ? "0:00" : format_duration(left).c_str());
  std::fflush(out_);
}

void Progress::close() {
  {
    std::lock_guard lock(mutex_);
    if (closed_) return;
    closed_ = true;
    if (bar_) {
      draw_locked();
      std::fputc('\n', out_);
      std::fflush(out_);
    }
  }
  wake_.notify_all();
  if (ticker_.joinable()) ticker_.join();
}

}  // namespace engrais::experiments
