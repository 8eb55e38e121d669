// Time per scan and accuracy of the findlines algorithms (the six and, with PCL, pcl-ransac) on
// the same scans of the four paper fields. Counters: median_us / p99_us per scan (thread CPU time),
// points (input after clustering), top10_median_us / top10_points (the tenth of the scans with
// the most points), max_points, recall (lane_recall: of the nearest visible row on each side) /
// precision of the true rows (intercept within 5 cm, angle within 2 deg), icpt_err_cm (mean
// |intercept error| of the found rows), digest (a 32-bit hash of every line found: an
// optimisation that must not change results keeps it).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <functional>
#include <numbers>
#include <string>

#include "engrais/findlines/line_extractor.hpp"
#include "engrais/findlines/pcl_ransac.hpp"
#include "scenarios.hpp"

namespace {

using engrais::findlines::Result;
using engrais::findlines::bench::ScanCase;

struct Accuracy {
  double rows = 0, found = 0, lines = 0, good = 0, error = 0;
  // The visible rows nearest the sensor on each side (smallest |b| with b >= 0 and b < 0): the
  // lane's own rows, the ones navigation needs.
  double lane_rows = 0, lane_found = 0;

  static bool near(const engrais::geometry::Line& l, const engrais::findlines::bench::TrueRow& r) {
    return std::abs(l.intercept - r.intercept) <= 0.05 &&
           std::abs(std::atan(l.slope) - std::atan(r.slope)) <= 2.0 * std::numbers::pi / 180;
  }
  void add(const Result& res, const ScanCase& c) {
    const engrais::findlines::bench::TrueRow* lane[2] = {nullptr, nullptr};  // left, right
    for (const auto& row : c.rows) {
      if (!row.visible) continue;
      ++rows;
      double best = 1e9;
      for (const auto& l : res.lines) {
        if (near(l, row)) best = std::min(best, std::abs(l.intercept - row.intercept));
      }
      if (best < 1e9) {
        ++found;
        error += best;
      }
      const auto*& side = lane[row.intercept >= 0 ? 0 : 1];
      if (side == nullptr || std::abs(row.intercept) < std::abs(side->intercept)) side = &row;
    }
    for (const auto* row : lane) {
      if (row == nullptr) continue;
      ++lane_rows;
      lane_found += std::any_of(res.lines.begin(), res.lines.end(),
                                [&](const auto& l) { return near(l, *row); });
    }
    for (const auto& l : res.lines) {
      ++lines;
      good += std::any_of(c.rows.begin(), c.rows.end(), [&](const auto& r) { return near(l, r); });
    }
  }
};

// FNV-1a over the bits of each line's slope, intercept and support, scan after scan.
struct Digest {
  std::uint32_t hash = 2166136261U;
  void mix(std::uint64_t v) {
    for (int byte = 0; byte < 8; ++byte) {
      hash = (hash ^ static_cast<std::uint32_t>((v >> (8 * byte)) & 0xFFU)) * 16777619U;
    }
  }
  void add(const Result& r) {
    mix(r.lines.size());
    for (const auto& l : r.lines) {
      mix(std::bit_cast<std::uint64_t>(l.slope));
      mix(std::bit_cast<std::uint64_t>(l.intercept));
      mix(l.support);
    }
  }
};

using Runner = std::function<Result(const ScanCase&)>;
using ScanSet = const std::vector<ScanCase>& (*)();

// Per-scan time as this thread's CPU time, so that other work on the machine does not inflate it.
double thread_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

void run(benchmark::State& state, const std::function<Runner()>& make,
         const std::vector<ScanCase>& scans) {
  Runner runner = make();
  Digest digest;
  std::vector<double> us;
  std::vector<std::pair<std::size_t, double>> by_points;  // (input points, us) per scan
  us.reserve(scans.size());
  Accuracy acc;
  double points = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const ScanCase& c = scans[i++ % scans.size()];
    const double t0 = thread_us();
    Result r = runner(c);
    const double t1 = thread_us();
    benchmark::DoNotOptimize(r);
    us.push_back(t1 - t0);
    by_points.emplace_back(r.input_points, t1 - t0);
    acc.add(r, c);
    digest.add(r);
    points += static_cast<double>(r.input_points);
  }
  std::sort(us.begin(), us.end());
  // The largest scans: how the time grows with the number of points (the original's measurements
  // suggested Pearl and Ruby grow super-linearly), and the figure for the biggest inputs.
  std::sort(by_points.begin(), by_points.end());
  const std::size_t top = std::max<std::size_t>(by_points.size() / 10, 1);
  std::vector<double> top_us;
  double top_points = 0;
  for (std::size_t k = by_points.size() - top; k < by_points.size(); ++k) {
    top_us.push_back(by_points[k].second);
    top_points += static_cast<double>(by_points[k].first);
  }
  std::sort(top_us.begin(), top_us.end());
  state.counters["top10_median_us"] = top_us[top_us.size() / 2];
  state.counters["top10_points"] = top_points / static_cast<double>(top);
  state.counters["max_points"] = static_cast<double>(by_points.back().first);
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
  state.counters["points"] = points / static_cast<double>(us.size());
  state.counters["recall"] = acc.found / std::max(acc.rows, 1.0);
  state.counters["lane_recall"] = acc.lane_found / std::max(acc.lane_rows, 1.0);
  state.counters["precision"] = acc.good / std::max(acc.lines, 1.0);
  state.counters["icpt_err_cm"] = 100.0 * acc.error / std::max(acc.found, 1.0);
  state.counters["lines"] = acc.lines / static_cast<double>(us.size());
  state.counters["digest"] = static_cast<double>(digest.hash);
}

// One benchmark over a scan set; every scan is one timed call. The set is rendered on first use,
// so a filter that leaves out the dense field does not pay for it.
void register_bench(const std::string& label, std::function<Runner()> make, ScanSet scans,
                    std::size_t count) {
  benchmark::RegisterBenchmark(label.c_str(), [make = std::move(make), scans](
                                                  benchmark::State& s) { run(s, make, scans()); })
      ->Iterations(static_cast<benchmark::IterationCount>(count))
      ->Unit(benchmark::kMicrosecond);
}

std::function<Runner()> extractor(std::string_view name, const engrais::findlines::Params& params) {
  return [name, params] {
    // One extractor per lidar, as on the robot; scans come in driving order.
    auto front = std::shared_ptr(engrais::findlines::make_line_extractor(name, params, 1));
    auto back = std::shared_ptr(engrais::findlines::make_line_extractor(name, params, 2));
    return Runner([front, back](const ScanCase& c) {
      return (c.lidar == 0 ? front : back)->extract(c.points);
    });
  };
}

}  // namespace

int main(int argc, char** argv) {
  const ScanSet scans = engrais::findlines::bench::all_scans;
  const ScanSet dense = engrais::findlines::bench::dense_scans;
  const std::size_t scan_count = scans().size();
  const std::size_t dense_count = engrais::findlines::bench::dense_scan_count();
  std::printf("%zu scans rendered by the %s, %zu dense-field scans\n", scan_count,
              engrais::findlines::bench::renderer_name(), dense_count);
  for (const auto name : engrais::findlines::algorithm_names()) {
    register_bench(std::string(name), extractor(name, {}), scans, scan_count);
  }
  // The raw-point algorithms with the original's greedy labelling instead of the expansion, so
  // that the two labellings can be compared on the same scans.
  engrais::findlines::Params greedy;
  greedy.raw_labelling = engrais::findlines::Labelling::kGreedy;
  for (const std::string_view name : {"pearl", "ruby", "ruby-genetic"}) {
    register_bench(std::string(name) + "+greedy", extractor(name, greedy), scans, scan_count);
  }
  // pcl-ransac on the one-point variants' clusters (its default fits the raw returns).
  if (engrais::findlines::pcl_ransac_available()) {
    engrais::findlines::Params clustered;
    clustered.pcl_ransac.clustered = true;
    clustered.pcl_ransac.min_inliers = 4;
    register_bench("pcl-ransac+clustered", extractor("pcl-ransac", clustered), scans, scan_count);
  }
  // The 360-point inputs for the raw-point algorithms, PCL beside them.
  for (const std::string_view name : {"pearl", "ruby", "ruby-genetic"}) {
    register_bench(std::string(name) + "@dense", extractor(name, {}), dense, dense_count);
  }
  if (engrais::findlines::pcl_ransac_available()) {
    register_bench("pcl-ransac@dense", extractor("pcl-ransac", {}), dense, dense_count);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
