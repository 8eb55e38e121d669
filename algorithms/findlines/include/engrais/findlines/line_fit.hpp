// Least-squares fits of y = slope * x + intercept that never produce NaN: degenerate inputs
// (fewer than two points, coincident points, a vertical set) yield no line at all.
#pragma once

#include <cmath>
#include <optional>
#include <span>

#include "engrais/geometry/types.hpp"

namespace engrais::findlines {

struct LineCoefficients {
  double slope = 0.0;
  double intercept = 0.0;
};

struct FitOptions {
  bool orthogonal = true;  // total least squares (perpendicular residuals); else OLS of y on x
  bool weighted = false;   // use Point2::weight
};

// Streaming accumulator: add points, then solve. Sums are taken relative to the first point so
// that distant points do not lose precision.
class LineAccumulator {
 public:
  // Inline: the engine adds every point to a line several times per iteration.
  void add(const geometry::Point2& p, double weight = 1.0) {
    if (!(weight > 0.0) || !std::isfinite(p.x) || !std::isfinite(p.y)) return;
    if (n_ == 0) {
      ox_ = p.x;
      oy_ = p.y;
    }
    const double x = p.x - ox_, y = p.y - oy_;
    ++n_;
    w_ += weight;
    sx_ += weight * x;
    sy_ += weight * y;
    sxx_ += weight * x * x;
    sxy_ += weight * x * y;
    syy_ += weight * y * y;
  }
  void clear() { *this = LineAccumulator{}; }
  double total_weight() const { return w_; }
  std::size_t count() const { return n_; }
  std::optional<LineCoefficients> solve(bool orthogonal) const;

 private:
  std::size_t n_ = 0;
  double ox_ = 0.0, oy_ = 0.0;  // origin of the shifted sums
  double w_ = 0.0, sx_ = 0.0, sy_ = 0.0, sxx_ = 0.0, sxy_ = 0.0, syy_ = 0.0;
};

std::optional<LineCoefficients> fit_line(std::span<const geometry::Point2> points,
                                         const FitOptions& options = {});

}  // namespace engrais::findlines
