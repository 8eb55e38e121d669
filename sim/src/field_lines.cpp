#include "engrais/sim/field_lines.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace engrais::sim {

XCurve::XCurve(std::vector<geometry::Point2> points) : points_(std::move(points)) {
  if (points_.size() < 2) throw std::invalid_argument("XCurve: needs at least two points");
  for (std::size_t i = 1; i < points_.size(); ++i) {
    if (!(points_[i].x > points_[i - 1].x))
      throw std::invalid_argument("XCurve: x must be strictly ascending (point " +
                                  std::to_string(i) + ")");
  }
}

XCurve XCurve::straight(double y, double x_first, double x_last) {
  if (!(x_last > x_first)) x_last = x_first + 1.0;
  return XCurve({{x_first, y}, {x_last, y}});
}

std::size_t XCurve::segment_at(double x) const {
  const auto it = std::upper_bound(points_.begin() + 1, points_.end() - 1, x,
                                   [](double v, const geometry::Point2& p) { return v < p.x; });
  return static_cast<std::size_t>(it - points_.begin()) - 1;
}

double XCurve::y_at(double x) const {
  if (points_.empty()) return 0.0;
  const std::size_t i = segment_at(x);
  const auto& a = points_[i];
  const auto& b = points_[i + 1];
  return a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x);
}

double XCurve::heading_at(double x) const {
  if (points_.empty()) return 0.0;
  const std::size_t i = segment_at(x);
  return std::atan2(points_[i + 1].y - points_[i].y, points_[i + 1].x - points_[i].x);
}

double XCurve::segment_distance(std::size_t i, double x, double y) const {
  const auto& a = points_[i];
  const auto& b = points_[i + 1];
  const double dx = b.x - a.x, dy = b.y - a.y;
  double f = ((x - a.x) * dx + (y - a.y) * dy) / (dx * dx + dy * dy);
  // The end segments continue without end, the inner ones are closed segments.
  if (i > 0) f = std::max(f, 0.0);
  if (i + 2 < points_.size()) f = std::min(f, 1.0);
  return std::hypot(x - (a.x + f * dx), y - (a.y + f * dy));
}

double XCurve::distance_to(double x, double y) const {
  if (points_.empty()) return 0.0;
  const std::size_t at = segment_at(x);
  double best = segment_distance(at, x, y);
  // A segment farther than `best` along x cannot be closer: search outward until that holds.
  for (std::size_t i = at; i-- > 0;) {
    if (x - points_[i + 1].x > best) break;
    best = std::min(best, segment_distance(i, x, y));
  }
  for (std::size_t i = at + 1; i + 1 < points_.size(); ++i) {
    if (points_[i].x - x > best) break;
    best = std::min(best, segment_distance(i, x, y));
  }
  return best;
}

namespace {

constexpr std::size_t kMinWindowCrops = 8;

// Weighted polynomial fit of y against (x - at) of degree `degree`; returns its value at `at`.
double local_fit(const std::vector<geometry::Point2>& pts, std::size_t lo, std::size_t hi,
                 double at, double half_window, int degree) {
  const int n = degree + 1;
  Eigen::MatrixXd ata = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd atb = Eigen::VectorXd::Zero(n);
  for (std::size_t i = lo; i < hi; ++i) {
    const double u = (pts[i].x - at) / half_window;
    const double t = 1.0 - std::pow(std::min(std::abs(u), 1.0), 3.0);
    const double w = t * t * t;
    Eigen::VectorXd row(n);
    for (int k = 0; k < n; ++k) row[k] = std::pow(u, k);
    ata += w * row * row.transpose();
    atb += w * row * pts[i].y;
  }
  return ata.ldlt().solve(atb)[0];
}

// Samples every `step` over a span: a million is a 100 km row or lane at 0.1 m, so anything more
// is a corrupt file, and the count would not even fit the integer it is converted to.
std::size_t sample_count(double x0, double x1, double step, const char* what, double slack) {
  const double span = std::ceil((x1 - x0) / step - slack);
  if (!std::isfinite(span) || !(span <= 1e6))
    throw std::invalid_argument(std::string(what) + " spans x = " + std::to_string(x0) + " .. " +
                                std::to_string(x1) + " m: too long for a field");
  return std::max<std::size_t>(2, static_cast<std::size_t>(std::max(span, 0.0)) + 1);
}

}  // namespace

XCurve fit_row_curve(std::vector<geometry::Point2> crops, double step, double min_half_window) {
  if (crops.empty()) throw std::invalid_argument("fit_row_curve: no crop");
  std::sort(crops.begin(), crops.end(),
            [](const geometry::Point2& a, const geometry::Point2& b) { return a.x < b.x; });
  const double x_first = crops.front().x, x_last = crops.back().x;
  if (crops.size() < 2 || x_last - x_first < 0.05) {
    double mean = 0.0;
    for (const auto& p : crops) mean += p.y / static_cast<double>(crops.size());
    return XCurve::straight(mean, x_first - 0.05, x_last + 0.05);
  }
  const auto samples = sample_count(x_first, x_last, step, "a row", 1e-9);
  std::vector<geometry::Point2> line;
  line.reserve(samples);
  for (std::size_t j = 0; j < samples; ++j) {
    const double at = j + 1 == samples ? x_last
                                       : x_first + static_cast<double>(j) * (x_last - x_first) /
                                                       static_cast<double>(samples - 1);
    // Widen the window until it holds enough crops; the tricube weight of the farthest one must
    // not vanish, hence the 20 % beyond it.
    std::vector<double> gaps;
    gaps.reserve(crops.size());
    for (const auto& p : crops) gaps.push_back(std::abs(p.x - at));
    const std::size_t kth = std::min(kMinWindowCrops, crops.size()) - 1;
    std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(kth), gaps.end());
    const double half_window = std::max(min_half_window, 1.2 * gaps[kth] + 1e-6);
    const auto lo = static_cast<std::size_t>(
        std::lower_bound(crops.begin(), crops.end(), at - half_window,
                         [](const geometry::Point2& p, double v) { return p.x < v; }) -
        crops.begin());
    const auto hi = static_cast<std::size_t>(
        std::upper_bound(crops.begin(), crops.end(), at + half_window,
                         [](double v, const geometry::Point2& p) { return v < p.x; }) -
        crops.begin());
    const double span = crops[hi - 1].x - crops[lo].x;
    // A quadratic needs crops spread along the window, a line needs two distinct x.
    const int degree = (hi - lo >= 6 && span >= 0.5 * half_window) ? 2 : (span > 0.05 ? 1 : 0);
    line.push_back({at, local_fit(crops, lo, hi, at, half_window, degree)});
  }
  return XCurve(std::move(line));
}

double row_gap_at(const XCurve& lower, const XCurve& upper, double x) {
  const double heading = 0.5 * (lower.heading_at(x) + upper.heading_at(x));
  return (upper.y_at(x) - lower.y_at(x)) * std::cos(heading);
}

std::vector<LaneLine> lanes_between(const std::vector<XCurve>& rows,
                                    const std::vector<RowExtent>& extents, double step) {
  if (rows.size() != extents.size())
    throw std::invalid_argument("lanes_between: one extent per row expected");
  std::vector<LaneLine> lanes;
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
    LaneLine lane;
    lane.x_start = std::min(extents[k].x_first, extents[k + 1].x_first);
    lane.x_end = std::max(extents[k].x_last, extents[k + 1].x_last);
    const double x0 = lane.x_start, x1 = std::max(lane.x_end, lane.x_start + step);
    const auto samples = sample_count(x0, x1, step, "a lane", 0.0);
    std::vector<geometry::Point2> centre;
    for (std::size_t j = 0; j < samples; ++j) {
      const double x = x0 + static_cast<double>(j) * (x1 - x0) / static_cast<double>(samples - 1);
      centre.push_back({x, 0.5 * (rows[k].y_at(x) + rows[k + 1].y_at(x))});
    }
    lane.centre = XCurve(std::move(centre));
    lanes.push_back(std::move(lane));
  }
  return lanes;
}

}  // namespace engrais::sim
