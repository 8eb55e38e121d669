// The neighbourhood N of the energy (docs/design/findlines.md, section 2): the symmetric
// k-nearest-neighbour graph (Euclidean), each edge weighted w_pq = lambda * exp(-|p - q|^2 /
// zeta^2). Restricting the pair penalty to N keeps it O(n k) instead of all pairs' O(n^2).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "engrais/geometry/types.hpp"

namespace engrais::findlines {

// The most neighbours per point build_knn_neighbourhood keeps (it holds them in a fixed array).
inline constexpr std::size_t kMaxNeighbourhoodK = 16;

struct NeighbourEdge {
  std::uint32_t p = 0;  // p < q
  std::uint32_t q = 0;
  double weight = 0.0;
};

struct Neighbourhood {
  std::vector<NeighbourEdge> edges;  // each unordered pair once
  // CSR adjacency: the neighbours of i are adjacent[offsets[i] .. offsets[i + 1]).
  std::vector<std::uint32_t> offsets;
  std::vector<std::uint32_t> adjacent;
  std::vector<double> adjacent_weight;

  std::size_t size() const { return offsets.empty() ? 0 : offsets.size() - 1; }

  // Buffers of the construction, kept so that one call per scan allocates nothing.
  struct Scratch {
    std::vector<std::uint32_t> order;
    std::vector<std::uint64_t> rows;  // pair bits, ceil(n / 64) words per point
    std::vector<std::uint32_t> fill;
  } scratch;
};

// q is in N(p) when q is among the k nearest points of p or p among those of q, or when the two
// are at most `scan_order` apart in the input order. The kNN alone leaves one stem's dozen raw
// returns as an island linked to nothing else; consecutive returns of a scan join neighbouring
// stems of the row being swept, and a pair across rows costs nothing (w ~ 0 beyond 3 zeta).
// The kNN is found by a sweep over the points sorted along their wider axis, not with PCL's
// kd-tree: on bench_neighbourhood's scans (CPU time per scan, this 2-core machine) the whole
// neighbourhood takes 27 us on the paper fields' raw returns (114 points on average), 9 us on their
// clusters (46) and 97 us on the dense field's scans (338), where pcl::KdTreeFLANN's tree build and
// k-nearest searches alone take 328, 140 and 974 us, 10-15 times as long; and its float
// coordinates pick other neighbours at near ties (3 of the 1060 raw scans), which would change
// the extractors' results.
void build_knn_neighbourhood(std::span<const geometry::Point2> points, std::size_t k, double zeta,
                             double lambda, Neighbourhood& out, std::size_t scan_order = 0);

}  // namespace engrais::findlines
