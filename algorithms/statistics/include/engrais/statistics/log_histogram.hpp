// Percentiles of a stream too long to keep (a findlines time per scan over hours of driving):
// counts in bins of equal ratio, so a percentile is known to within half a bin, relative, in a
// memory fixed by the range and the resolution, not by the stream's length.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <vector>

namespace engrais::statistics {

class LogHistogram {
 public:
  // Bins of ratio (1 + resolution) from lo to hi (0 < lo < hi, resolution > 0); values below lo
  // (zero and negatives included) count in the first bin, above hi in the last.
  LogHistogram(double lo, double hi, double resolution)
      : lo_(lo), log_ratio_(std::log1p(resolution)) {
    if (!(lo > 0) || !(hi > lo) || !(resolution > 0) || !std::isfinite(hi)) {
      throw std::invalid_argument("LogHistogram: needs 0 < lo < hi and resolution > 0");
    }
    counts_.assign(static_cast<std::size_t>(std::ceil(std::log(hi / lo) / log_ratio_)) + 1, 0);
  }

  void add(double value) {
    std::size_t bin = 0;
    if (value > lo_) {
      const double b = std::floor(std::log(value / lo_) / log_ratio_);
      bin = b >= static_cast<double>(counts_.size() - 1) ? counts_.size() - 1
                                                         : static_cast<std::size_t>(b);
    }
    ++counts_[bin];
    ++count_;
  }

  std::size_t count() const { return count_; }
  std::size_t bins() const { return counts_.size(); }

  // statistics::percentile's definition (linear between the ranks around q * (count - 1), q
  // clamped to [0, 1]) applied to the samples as the histogram holds them, each at its bin's
  // geometric centre: so within half a bin of the exact percentile of the same samples. NaN when
  // empty.
  double percentile(double q) const {
    if (count_ == 0) return std::numeric_limits<double>::quiet_NaN();
    q = q < 0 ? 0 : (q > 1 ? 1 : q);
    const double pos = q * static_cast<double>(count_ - 1);
    const auto lower_rank = static_cast<std::size_t>(std::floor(pos));
    const std::size_t upper_rank = lower_rank + 1 < count_ ? lower_rank + 1 : lower_rank;
    const double lower = centre(bin_of_rank(lower_rank));
    const double upper = centre(bin_of_rank(upper_rank));
    return lower + (upper - lower) * (pos - static_cast<double>(lower_rank));
  }

 private:
  // The bin holding the sample of this rank (0: the smallest) once the samples are sorted.
  std::size_t bin_of_rank(std::size_t rank) const {
    std::size_t seen = 0;
    std::size_t bin = 0;
    for (; bin + 1 < counts_.size(); ++bin) {
      seen += counts_[bin];
      if (seen > rank) break;
    }
    return bin;
  }
  double centre(std::size_t bin) const {
    return lo_ * std::exp((static_cast<double>(bin) + 0.5) * log_ratio_);
  }

  double lo_;
  double log_ratio_;
  std::vector<std::size_t> counts_;
  std::size_t count_ = 0;
};

}  // namespace engrais::statistics
