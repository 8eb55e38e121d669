#include "engrais/experiments/bench_stats.hpp"

#include <algorithm>
#include <cmath>

namespace engrais::experiments {

Interval wilson_interval(std::size_t successes, std::size_t n, double z) {
  if (n == 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(std::min(successes, n)) / nn;
  const double z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denom;
  const double half = z / denom * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn));
  // At p = 0 or 1 the bound is exactly 0 or 1; rounding must not leave it a hair inside.
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half),
          successes >= n ? 1.0 : std::min(1.0, centre + half)};
}

void LogLogAccumulator::add(double n, double t) {
  if (!(n > 0.0) || !(t > 0.0) || !std::isfinite(n) || !std::isfinite(t)) return;
  const double x = std::log(n), y = std::log(t);
  ++count_;
  sx_ += x;
  sy_ += y;
  sxx_ += x * x;
  sxy_ += x * y;
  syy_ += y * y;
}

void LogLogAccumulator::merge(const LogLogAccumulator& o) {
  count_ += o.count_;
  sx_ += o.sx_;
  sy_ += o.sy_;
  sxx_ += o.sxx_;
  sxy_ += o.sxy_;
  syy_ += o.syy_;
}

PowerLawFit LogLogAccumulator::fit() const {
  PowerLawFit f;
  f.samples = count_;
  if (count_ < 2) return f;
  const double n = static_cast<double>(count_);
  const double vxx = sxx_ - sx_ * sx_ / n;
  const double vxy = sxy_ - sx_ * sy_ / n;
  const double vyy = syy_ - sy_ * sy_ / n;
  // All samples at one n: the exponent is undefined.
  if (!(vxx > 1e-12 * std::max(1.0, sxx_))) return f;
  f.k = vxy / vxx;
  f.c = std::exp((sy_ - f.k * sx_) / n);
  f.r2 = vyy > 0.0 ? std::clamp(vxy * vxy / (vxx * vyy), 0.0, 1.0) : 1.0;
  return f;
}

PowerLawFit fit_power_law(const std::vector<std::pair<double, double>>& samples) {
  LogLogAccumulator acc;
  for (const auto& [n, t] : samples) acc.add(n, t);
  return acc.fit();
}

}  // namespace engrais::experiments
