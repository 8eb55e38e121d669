#include "engrais/findlines/line_fit.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace engrais::findlines {
namespace {

// Relative tolerance below which a spread counts as zero (coincident or vertical points).
constexpr double kDegenerate = 1e-12;
// A line steeper than this is as good as vertical and cannot be written as y = a x + b.
constexpr double kMaxSlope = 1e6;

}  // namespace

std::optional<LineCoefficients> LineAccumulator::solve(bool orthogonal) const {
  if (n_ < 2 || !(w_ > 0.0)) return std::nullopt;
  const double mx = sx_ / w_, my = sy_ / w_;
  Eigen::Matrix2d scatter;
  scatter << sxx_ / w_ - mx * mx, sxy_ / w_ - mx * my, sxy_ / w_ - mx * my, syy_ / w_ - my * my;
  const double spread = scatter.trace();
  if (!(spread > 0.0) || !std::isfinite(spread)) return std::nullopt;

  double slope = 0.0;
  if (orthogonal) {
    // Principal axis of the 2x2 scatter [[a, b], [b, c]] in closed form: the eigenvector of
    // lambda = (a + c) / 2 + sqrt(((a - c) / 2)^2 + b^2), taken from the better-conditioned row.
    const double a = scatter(0, 0), b = scatter(0, 1), c = scatter(1, 1);
    const double half = 0.5 * (a - c);
    const double root = std::sqrt(half * half + b * b);
    double dx = 0.0, dy = 0.0;
    if (half >= 0.0) {
      dx = half + root;  // lambda - c
      dy = b;
    } else {
      dx = b;
      dy = root - half;  // lambda - a
    }
    if (!(std::abs(dx) + std::abs(dy) > kDegenerate * spread)) return std::nullopt;  // isotropic
    if (std::abs(dx) * kMaxSlope <= std::abs(dy)) return std::nullopt;
    slope = dy / dx;
  } else {
    if (scatter(0, 0) <= kDegenerate * spread) return std::nullopt;
    slope = scatter(0, 1) / scatter(0, 0);
  }
  if (!std::isfinite(slope) || std::abs(slope) > kMaxSlope) return std::nullopt;
  const double intercept = (my + oy_) - slope * (mx + ox_);
  if (!std::isfinite(intercept)) return std::nullopt;
  return LineCoefficients{slope, intercept};
}

std::optional<LineCoefficients> fit_line(std::span<const geometry::Point2> points,
                                         const FitOptions& options) {
  LineAccumulator acc;
  for (const auto& p : points) acc.add(p, options.weighted ? p.weight : 1.0);
  return acc.solve(options.orthogonal);
}

}  // namespace engrais::findlines
