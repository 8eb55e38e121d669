#include "engrais/findlines/neighbourhood.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

namespace engrais::findlines {

void build_knn_neighbourhood(std::span<const geometry::Point2> points, std::size_t k, double zeta,
                             double lambda, Neighbourhood& out, std::size_t scan_order) {
  const std::size_t n = points.size();
  out.edges.clear();
  out.offsets.assign(n + 1, 0);
  out.adjacent.clear();
  out.adjacent_weight.clear();
  if (n < 2) return;
  k = std::min(k, n - 1);

  double min_x = points[0].x, max_x = min_x, min_y = points[0].y, max_y = min_y;
  for (const auto& p : points) {
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y);
    max_y = std::max(max_y, p.y);
  }
  const bool along_x = (max_x - min_x) >= (max_y - min_y);
  const auto key = [&](std::uint32_t i) { return along_x ? points[i].x : points[i].y; };

  std::vector<std::uint32_t>& order = out.scratch.order;
  order.resize(n);
  std::iota(order.begin(), order.end(), 0U);
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });

  auto& pairs = out.scratch.pairs;
  pairs.clear();
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::size_t d = 1; d <= scan_order && i + d < n; ++d) {
      pairs.emplace_back(i, static_cast<std::uint32_t>(i + d));
    }
  }
  auto& best = out.scratch.best;  // max-heap on squared distance
  for (std::size_t r = 0; r < n && k > 0; ++r) {
    const std::uint32_t i = order[r];
    best.clear();
    const auto consider = [&](std::uint32_t j) {
      const double dx = points[i].x - points[j].x, dy = points[i].y - points[j].y;
      const double d2 = dx * dx + dy * dy;
      if (best.size() < k) {
        best.emplace_back(d2, j);
        std::push_heap(best.begin(), best.end());
      } else if (d2 < best.front().first) {
        std::pop_heap(best.begin(), best.end());
        best.back() = {d2, j};
        std::push_heap(best.begin(), best.end());
      }
    };
    const auto bound = [&] {
      return best.size() < k ? std::numeric_limits<double>::infinity() : best.front().first;
    };
    std::size_t lo = r, hi = r + 1;
    bool left = lo > 0, right = hi < n;
    while (left || right) {
      if (left) {
        const double d = key(i) - key(order[lo - 1]);
        if (d * d >= bound()) {
          left = false;
        } else {
          consider(order[--lo]);
          left = lo > 0;
        }
      }
      if (right) {
        const double d = key(order[hi]) - key(i);
        if (d * d >= bound()) {
          right = false;
        } else {
          consider(order[hi++]);
          right = hi < n;
        }
      }
    }
    for (const auto& [d2, j] : best) pairs.emplace_back(std::min(i, j), std::max(i, j));
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());

  const double inv_zeta2 = 1.0 / (zeta * zeta);
  out.edges.reserve(pairs.size());
  for (const auto& [p, q] : pairs) {
    const double dx = points[p].x - points[q].x, dy = points[p].y - points[q].y;
    out.edges.push_back({p, q, lambda * std::exp(-(dx * dx + dy * dy) * inv_zeta2)});
    ++out.offsets[p + 1];
    ++out.offsets[q + 1];
  }
  for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] += out.offsets[i];
  out.adjacent.resize(out.offsets[n]);
  out.adjacent_weight.resize(out.offsets[n]);
  std::vector<std::uint32_t>& fill = out.scratch.fill;
  fill.assign(out.offsets.begin(), out.offsets.end() - 1);
  for (const auto& e : out.edges) {
    out.adjacent[fill[e.p]] = e.q;
    out.adjacent_weight[fill[e.p]++] = e.weight;
    out.adjacent[fill[e.q]] = e.p;
    out.adjacent_weight[fill[e.q]++] = e.weight;
  }
}

}  // namespace engrais::findlines
