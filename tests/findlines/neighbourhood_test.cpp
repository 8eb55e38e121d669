// The neighbourhood N of the labelling energy (each point's k nearest others). An earlier
// implementation summed the pair penalty over all cross-model pairs (O(n^2)); N has at most
// n * k edges.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "engrais/findlines/neighbourhood.hpp"

using engrais::findlines::build_knn_neighbourhood;
using engrais::findlines::Neighbourhood;
using engrais::geometry::PointSet;

TEST(Neighbourhood, MatchesABruteForceSymmetricKnn) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 20; ++trial) {
    PointSet pts(30 + static_cast<std::size_t>(trial));
    for (auto& p : pts) p = {u(rng), 0.3 * u(rng), 1.0};
    const std::size_t k = 1 + static_cast<std::size_t>(trial % 5);
    Neighbourhood nb;
    build_knn_neighbourhood(pts, k, 3.0, 4.0, nb);

    std::set<std::pair<std::uint32_t, std::uint32_t>> expected;
    for (std::uint32_t i = 0; i < pts.size(); ++i) {
      std::vector<std::pair<double, std::uint32_t>> d;
      for (std::uint32_t j = 0; j < pts.size(); ++j) {
        if (j != i) d.emplace_back(std::hypot(pts[i].x - pts[j].x, pts[i].y - pts[j].y), j);
      }
      std::sort(d.begin(), d.end());
      for (std::size_t r = 0; r < k; ++r)
        expected.emplace(std::min(i, d[r].second), std::max(i, d[r].second));
    }
    std::set<std::pair<std::uint32_t, std::uint32_t>> got;
    for (const auto& e : nb.edges) {
      EXPECT_LT(e.p, e.q);
      got.emplace(e.p, e.q);
      const double d2 = std::pow(pts[e.p].x - pts[e.q].x, 2) + std::pow(pts[e.p].y - pts[e.q].y, 2);
      EXPECT_NEAR(e.weight, 4.0 * std::exp(-d2 / 9.0), 1e-12);
    }
    EXPECT_EQ(got.size(), nb.edges.size()) << "duplicate edges";
    EXPECT_EQ(got, expected);
    EXPECT_LE(nb.edges.size(), pts.size() * k);
    // CSR adjacency lists each edge from both ends.
    ASSERT_EQ(nb.size(), pts.size());
    EXPECT_EQ(nb.adjacent.size(), 2 * nb.edges.size());
  }
}

TEST(Neighbourhood, TinyInputs) {
  Neighbourhood nb;
  build_knn_neighbourhood(PointSet{}, 4, 3.0, 4.0, nb);
  EXPECT_TRUE(nb.edges.empty());
  EXPECT_EQ(nb.size(), 0U);
  build_knn_neighbourhood(PointSet{{0, 0, 1}, {1, 0, 1}}, 4, 3.0, 4.0, nb);
  ASSERT_EQ(nb.edges.size(), 1U);
  EXPECT_EQ(nb.size(), 2U);
}
