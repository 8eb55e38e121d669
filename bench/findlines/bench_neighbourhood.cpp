// The neighbourhood N of the energy (docs/design/findlines.md, section 2) on the scans of
// bench_findlines: the library's sweep (build_knn_neighbourhood, k = 4 and the next point in scan
// order, as the extractors use it) against PCL's kd-tree (pcl::KdTreeFLANN) finding the same k
// nearest. Inputs are the raw returns (Pearl, Ruby, Ruby Genetic) and their centre-of-mass clusters
// (the one-point variants), both pushed to the stem centres as the extractors do.
//
// The kd-tree figure is a lower bound of what a kd-tree neighbourhood would cost: its tree build
// and searches plus the library's assembly of the edges and adjacency (build_knn_neighbourhood
// with k = 0, which keeps only the scan-order pairs), without merging the two pair sets.
// Counters: points (mean per scan), edges (mean per scan), differ (scans whose kd-tree pairs are
// not exactly the sweep's: the same neighbours are what would keep the findlines digests).
#include <benchmark/benchmark.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "engrais/findlines/clustering.hpp"
#include "engrais/findlines/neighbourhood.hpp"
#include "engrais/findlines/params.hpp"
#include "scenarios.hpp"

namespace {

namespace fl = engrais::findlines;
using engrais::geometry::PointSet;
using Pairs = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

const fl::Params kParams;

// The extractors' inputs of every scan of a set: raw (corrected) or clustered.
std::vector<PointSet> inputs(const std::vector<fl::bench::ScanCase>& scans, bool clustered) {
  std::vector<PointSet> out;
  PointSet corrected;
  for (const auto& c : scans) {
    fl::push_to_stem_centres(c.points, kParams.stem_radius, corrected);
    out.push_back(clustered ? fl::cluster_center_of_mass(corrected, kParams.cluster_epsilon)
                            : corrected);
  }
  return out;
}

struct KdTree {
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  pcl::Indices found;
  std::vector<float> d2;

  // Builds the tree on `points` and calls visit(i, j) for each of the k nearest j of each i.
  template <typename Visit>
  void knn(const PointSet& points, std::size_t k, Visit&& visit) {
    auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    cloud->reserve(points.size());
    for (const auto& p : points) {
      cloud->push_back({static_cast<float>(p.x), static_cast<float>(p.y), 0.0F});
    }
    tree.setInputCloud(cloud);
    const int want = static_cast<int>(std::min(k + 1, points.size()));
    for (std::size_t i = 0; i < points.size(); ++i) {
      tree.nearestKSearch(static_cast<int>(i), want, found, d2);
      // The point itself comes first unless another lies on it; drop it, else the farthest.
      auto self = std::find(found.begin(), found.end(), static_cast<int>(i));
      found.erase(self != found.end() ? self : found.end() - 1);
      for (const int j : found) visit(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
    }
  }
};

Pairs kdtree_pairs(const PointSet& points, KdTree& kd) {
  Pairs pairs;
  const std::size_t k = std::min(kParams.neighbourhood_k, points.size() - 1);
  kd.knn(points, k, [&](std::uint32_t i, std::uint32_t j) {
    pairs.emplace_back(std::min(i, j), std::max(i, j));
  });
  for (std::uint32_t i = 0; i + 1 < points.size(); ++i) {
    for (std::size_t d = 1; d <= kParams.neighbourhood_scan_order && i + d < points.size(); ++d) {
      pairs.emplace_back(i, static_cast<std::uint32_t>(i + d));
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

Pairs sweep_pairs(const fl::Neighbourhood& n) {
  Pairs pairs;
  for (const auto& e : n.edges) pairs.emplace_back(e.p, e.q);
  return pairs;
}

void sweep(benchmark::State& state, const std::vector<PointSet>& sets) {
  fl::Neighbourhood n;
  std::size_t i = 0;
  double points = 0, edges = 0;
  for (auto _ : state) {
    const PointSet& p = sets[i++ % sets.size()];
    fl::build_knn_neighbourhood(p, kParams.neighbourhood_k, kParams.zeta, kParams.lambda, n,
                                kParams.neighbourhood_scan_order);
    benchmark::DoNotOptimize(n.edges.data());
    points += static_cast<double>(p.size());
    edges += static_cast<double>(n.edges.size());
  }
  state.counters["points"] = points / static_cast<double>(state.iterations());
  state.counters["edges"] = edges / static_cast<double>(state.iterations());
}

void kdtree(benchmark::State& state, const std::vector<PointSet>& sets) {
  fl::Neighbourhood n;
  KdTree kd;
  std::size_t i = 0, pairs = 0;
  for (auto _ : state) {
    const PointSet& p = sets[i++ % sets.size()];
    if (p.size() >= 2) {
      kd.knn(p, std::min(kParams.neighbourhood_k, p.size() - 1),
             [&](std::uint32_t, std::uint32_t) { ++pairs; });
    }
    fl::build_knn_neighbourhood(p, 0, kParams.zeta, kParams.lambda, n,
                                kParams.neighbourhood_scan_order);
    benchmark::DoNotOptimize(n.edges.data());
  }
  benchmark::DoNotOptimize(pairs);
  // Outside the timing: do the kd-tree's pairs equal the sweep's, scan by scan?
  std::size_t differ = 0;
  for (const auto& p : sets) {
    if (p.size() < 2) continue;
    fl::build_knn_neighbourhood(p, kParams.neighbourhood_k, kParams.zeta, kParams.lambda, n,
                                kParams.neighbourhood_scan_order);
    differ += kdtree_pairs(p, kd) != sweep_pairs(n);
  }
  state.counters["differ"] = static_cast<double>(differ);
  state.counters["scans"] = static_cast<double>(sets.size());
}

void register_pair(const std::string& label, const std::vector<PointSet>& sets) {
  const auto count = static_cast<benchmark::IterationCount>(sets.size());
  benchmark::RegisterBenchmark(("sweep/" + label).c_str(),
                               [&sets](benchmark::State& s) { sweep(s, sets); })
      ->Iterations(count)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(("kdtree/" + label).c_str(),
                               [&sets](benchmark::State& s) { kdtree(s, sets); })
      ->Iterations(count)
      ->Unit(benchmark::kMicrosecond);
}

}  // namespace

int main(int argc, char** argv) {
  static const auto raw = inputs(fl::bench::all_scans(), false);
  static const auto clustered = inputs(fl::bench::all_scans(), true);
  static const auto dense = inputs(fl::bench::dense_scans(), false);
  std::printf("%zu scans of the paper fields, %zu dense-field scans\n", raw.size(), dense.size());
  register_pair("raw", raw);
  register_pair("clustered", clustered);
  register_pair("dense", dense);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
