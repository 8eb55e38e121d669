#include "engrais/navigation/row_direction.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>
#include <utility>
#include <vector>

namespace engrais::navigation {

namespace {

// Sum of squared counts of the points' offsets across `angle` in bands of width `band`, over
// two band phases (half a band apart) so that a row on a band edge is not split.
double concentration(const geometry::PointSet& points, double angle, double band) {
  const double s = std::sin(angle), c = std::cos(angle);
  double total = 0.0;
  for (const double phase : {0.0, 0.5}) {
    std::unordered_map<long, double> counts;
    for (const auto& p : points) {
      const double across = -s * p.x + c * p.y;
      counts[static_cast<long>(std::floor(across / band + phase))] += 1.0;
    }
    double sum = 0.0;
    for (const auto& [k, n] : counts) sum += n * n;
    total = std::max(total, sum);
  }
  return total;
}

}  // namespace

// One point per occupied cell of a `cell` grid, at the mean of the returns in it. A lidar
// returns a plant a metre away as about four times as many points as one four metres away, so
// counting returns lets a weed beside the robot outweigh a row of plants further on: the
// profile has to count objects.
geometry::PointSet one_point_per_object(const geometry::PointSet& points, double cell) {
  geometry::PointSet finite;
  for (const auto& q : points)
    if (std::isfinite(q.x) && std::isfinite(q.y)) finite.push_back(q);
  if (!(cell > 0.0)) return finite;
  std::map<std::pair<long, long>, std::pair<geometry::Point2, double>> cells;
  for (const auto& q : finite) {
    auto& [sum, n] = cells[{static_cast<long>(std::floor(q.x / cell)),
                            static_cast<long>(std::floor(q.y / cell))}];
    sum.x += q.x, sum.y += q.y, n += 1.0;
  }
  geometry::PointSet out;
  out.reserve(cells.size());
  for (const auto& [key, value] : cells) {
    geometry::Point2 m = value.first;
    m.x /= value.second, m.y /= value.second;
    out.push_back(m);
  }
  return out;
}

std::optional<double> row_direction(const geometry::PointSet& points, const RowDirectionParams& p) {
  if (!(p.object_cell >= 0.0)) return std::nullopt;
  return row_direction_of_objects(one_point_per_object(points, p.object_cell), p);
}

std::optional<double> row_direction_of_objects(const geometry::PointSet& objects,
                                               const RowDirectionParams& p) {
  if (!(p.step > 0.0) || !(p.band > 0.0)) return std::nullopt;
  if (objects.size() < p.min_points) return std::nullopt;
  const int n = static_cast<int>(std::floor(p.max_angle / p.step));
  std::vector<double> scores;
  double best = -1.0;
  for (int i = -n; i <= n; ++i) {
    scores.push_back(concentration(objects, i * p.step, p.band));
    best = std::max(best, scores.back());
  }
  // Few plants in narrow bands score the same over a span of directions: its middle.
  int first = n + 1, last = -n - 1;
  for (int i = -n; i <= n; ++i)
    if (scores[static_cast<std::size_t>(i + n)] >= best) first = std::min(first, i), last = i;
  const double best_angle = 0.5 * (first + last) * p.step;
  std::nth_element(scores.begin(), scores.begin() + static_cast<std::ptrdiff_t>(scores.size() / 2),
                   scores.end());
  const double median = scores[scores.size() / 2];
  if (!(best >= p.min_contrast * median)) return std::nullopt;
  // Most concentrated at the edge of the range: the rows run beyond it (or across the robot).
  if (first == -n || last == n) return std::nullopt;
  return best_angle;
}

RowBands::RowBands(const geometry::PointSet& objects, double angle, double half_width)
    : sin_(std::sin(angle)), cos_(std::cos(angle)), half_width_(half_width) {
  for (const auto& q : objects)
    if (std::isfinite(q.x) && std::isfinite(q.y))
      objects_.push_back({across(q), cos_ * q.x + sin_ * q.y});
  std::sort(objects_.begin(), objects_.end(),
            [](const Object& a, const Object& b) { return a.across < b.across; });
  // Two pointers over the sorted offsets: the most objects within half_width of any one.
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    while (objects_[lo].across < objects_[i].across - half_width_) ++lo;
    while (hi < objects_.size() && objects_[hi].across <= objects_[i].across + half_width_) ++hi;
    peak_ = std::max(peak_, hi - lo);
  }
}

double RowBands::across(const geometry::Point2& p) const {
  return -sin_ * p.x + cos_ * p.y;
}

std::pair<std::size_t, std::size_t> RowBands::band_of(const geometry::Point2& p) const {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return {0, 0};
  const double a = across(p);
  const auto lo = std::lower_bound(objects_.begin(), objects_.end(), a - half_width_,
                                   [](const Object& o, double v) { return o.across < v; });
  const auto hi = std::upper_bound(objects_.begin(), objects_.end(), a + half_width_,
                                   [](double v, const Object& o) { return v < o.across; });
  return {static_cast<std::size_t>(lo - objects_.begin()),
          static_cast<std::size_t>(hi - objects_.begin())};
}

std::size_t RowBands::support(const geometry::Point2& p) const {
  const auto [lo, hi] = band_of(p);
  return hi - lo;
}

std::size_t RowBands::plants(const geometry::Point2& p) const {
  const auto [lo, hi] = band_of(p);
  if (lo == hi) return 0;
  std::vector<double> along;
  along.reserve(hi - lo);
  for (std::size_t i = lo; i < hi; ++i) along.push_back(objects_[i].along);
  std::sort(along.begin(), along.end());
  std::size_t n = 1;
  for (std::size_t i = 1; i < along.size(); ++i)
    if (along[i] - along[i - 1] > plant_gap) ++n;
  return n;
}

}  // namespace engrais::navigation
