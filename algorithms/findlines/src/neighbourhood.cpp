#include "engrais/findlines/neighbourhood.hpp"

#include <algorithm>
#include <bit>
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

  // The pairs found are marked in one bit row per point (q > p in row p): reading the rows in
  // order gives them sorted and without duplicates, with no sort of the ~n (k + 1) pairs.
  const std::size_t words = (n + 63) / 64;
  auto& rows = out.scratch.rows;
  rows.assign(n * words, 0);
  const auto mark = [&](std::uint32_t a, std::uint32_t b) {
    const std::uint32_t p = std::min(a, b), q = std::max(a, b);
    rows[p * words + q / 64] |= std::uint64_t{1} << (q % 64);
  };
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::size_t d = 1; d <= scan_order && i + d < n; ++d) {
      mark(i, static_cast<std::uint32_t>(i + d));
    }
  }
  // The k nearest so far, unordered; `worst` indexes the farthest of them once there are k.
  k = std::min(k, kMaxNeighbourhoodK);
  double best_d2[kMaxNeighbourhoodK];
  std::uint32_t best_j[kMaxNeighbourhoodK];
  for (std::size_t r = 0; r < n && k > 0; ++r) {
    const std::uint32_t i = order[r];
    const double xi = points[i].x, yi = points[i].y, key_i = key(i);
    std::size_t count = 0, worst = 0;
    double bound = std::numeric_limits<double>::infinity();
    const auto consider = [&](std::uint32_t j) {
      const double dx = xi - points[j].x, dy = yi - points[j].y;
      const double d2 = dx * dx + dy * dy;
      if (count < k) {
        best_d2[count] = d2;
        best_j[count++] = j;
      } else if (d2 < bound) {
        best_d2[worst] = d2;
        best_j[worst] = j;
      } else {
        return;
      }
      if (count == k) {
        worst = 0;
        for (std::size_t t = 1; t < k; ++t) {
          if (best_d2[t] > best_d2[worst]) worst = t;
        }
        bound = best_d2[worst];
      }
    };
    std::size_t lo = r, hi = r + 1;
    bool left = lo > 0, right = hi < n;
    while (left || right) {
      if (left) {
        const double d = key_i - key(order[lo - 1]);
        if (d * d >= bound) {
          left = false;
        } else {
          consider(order[--lo]);
          left = lo > 0;
        }
      }
      if (right) {
        const double d = key(order[hi]) - key_i;
        if (d * d >= bound) {
          right = false;
        } else {
          consider(order[hi++]);
          right = hi < n;
        }
      }
    }
    for (std::size_t t = 0; t < count; ++t) mark(i, best_j[t]);
  }

  const double inv_zeta2 = 1.0 / (zeta * zeta);
  for (std::uint32_t p = 0; p < n; ++p) {
    for (std::size_t w = 0; w < words; ++w) {
      for (std::uint64_t bits = rows[p * words + w]; bits != 0; bits &= bits - 1) {
        const auto q = static_cast<std::uint32_t>(64 * w + std::countr_zero(bits));
        const double dx = points[p].x - points[q].x, dy = points[p].y - points[q].y;
        out.edges.push_back({p, q, lambda * std::exp(-(dx * dx + dy * dy) * inv_zeta2)});
        ++out.offsets[p + 1];
        ++out.offsets[q + 1];
      }
    }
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
