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

void LineAccumulator::add(const geometry::Point2& p, double weight) {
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

std::optional<LineCoefficients> LineAccumulator::solve(bool orthogonal) const {
  if (n_ < 2 || !(w_ > 0.0)) return std::nullopt;
  const double mx = sx_ / w_, my = sy_ / w_;
  Eigen::Matrix2d scatter;
  scatter << sxx_ / w_ - mx * mx, sxy_ / w_ - mx * my, sxy_ / w_ - mx * my, syy_ / w_ - my * my;
  const double spread = scatter.trace();
  if (!(spread > 0.0) || !std::isfinite(spread)) return std::nullopt;

  double slope = 0.0;
  if (orthogonal) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver;
    solver.computeDirect(scatter);
    const Eigen::Vector2d dir = solver.eigenvectors().col(1);  // largest eigenvalue
    if (std::abs(dir.x()) * kMaxSlope <= std::abs(dir.y())) return std::nullopt;
    slope = dir.y() / dir.x();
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
