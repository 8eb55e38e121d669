#include "engrais/experiments/bench_grid.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <map>
#include <mutex>
#include <numeric>
#include <thread>

#include "engrais/composition/logger.hpp"

namespace engrais::experiments {

double estimated_run_cost(const std::string& algorithm, const std::string& field) {
  // CPU seconds of one seed-1 run (engrais-sim, Release, 2-core AMD EPYC): Pearl, Ruby and Ruby
  // Genetic spend ~90 % of a run in findlines, and their time per call grows with the points.
  const bool slow = algorithm == "pearl" || algorithm == "ruby" || algorithm == "ruby-genetic";
  static const std::map<std::string, std::pair<double, double>> kByField{
      {"engrais1", {25.0, 5.3}},
      {"engrais2", {93.0, 5.8}},
      {"engrais3", {59.0, 5.1}},
      {"engrais4", {107.0, 11.8}}};
  const auto it = kByField.find(field);
  const auto [slow_cost, fast_cost] = it != kByField.end() ? it->second : std::pair{71.0, 7.0};
  return slow ? slow_cost : fast_cost;
}

std::vector<BenchJob> plan_jobs(const BenchOptions& o) {
  std::vector<BenchJob> jobs;
  jobs.reserve(o.run_count());
  const auto seeds = static_cast<std::size_t>(o.seeds);
  for (std::size_t a = 0; a < o.algorithms.size(); ++a) {
    for (std::size_t f = 0; f < o.fields.size(); ++f) {
      const double cost = estimated_run_cost(o.algorithms[a], o.fields[f].field.name);
      for (std::size_t s = 0; s < seeds; ++s) {
        const std::uint64_t seed = o.fields[f].seed ? *o.fields[f].seed + s : o.first_seed + s;
        jobs.push_back({(a * o.fields.size() + f) * seeds + s, a, f, seed, cost});
      }
    }
  }
  std::stable_sort(jobs.begin(), jobs.end(),
                   [](const BenchJob& l, const BenchJob& r) { return l.cost > r.cost; });
  return jobs;
}

namespace {

double mean(const std::vector<double>& v) {
  return v.empty() ? std::nan("")
                   : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

}  // namespace

RunRecord make_record(const std::string& algorithm, const std::string& field, std::uint64_t seed,
                      const SimRunResult& result, bool keep_trajectory) {
  const sim::RunSummary& s = result.summary;
  RunRecord r;
  r.algorithm = algorithm;
  r.field = field;
  r.seed = seed;
  r.success = s.score.success;
  r.crops_crushed = s.score.crushed.size();
  r.lanes_driven = s.score.lanes_driven_count();
  r.lane_count = s.score.lanes_driven.size();
  r.mse = s.score.mse_samples > 0 ? s.score.mse : std::nan("");
  r.mse_samples = s.score.mse_samples;
  r.sim_time_s = s.sim_time;
  r.wall_time_s = s.wall_time;
  const auto state = s.notes.find("final_state");
  r.final_state = state != s.notes.end() ? state->second : "";
  const auto reason = s.notes.find("final_reason");
  r.final_reason = reason != s.notes.end() ? reason->second : "";
  const auto& path = result.trajectory;
  for (std::size_t i = 1; i < path.size(); ++i)
    r.distance_m += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  if (!path.empty()) r.final_pose = {path.back().x, path.back().y, path.back().yaw};

  const auto& calls = result.findlines_calls;
  r.findlines_calls = calls.size();
  std::vector<double> points, ms;
  points.reserve(calls.size());
  ms.reserve(calls.size());
  for (const auto& [n, t] : calls) {
    points.push_back(n);
    ms.push_back(t * 1e3);
    if (n >= kFitMinPoints) r.loglog.add(n, t * 1e3);
  }
  r.points_per_scan = mean(points);
  r.time_mean_ms = mean(ms);
  r.time_median_ms = percentile(ms, 0.5);
  r.time_p99_ms = percentile(ms, 0.99);
  const std::size_t window = std::min(calls.size(), kPaperWindowCalls);
  r.points_first500 = mean(std::vector<double>(points.begin(), points.begin() + window));
  r.time_first500_mean_ms = mean(std::vector<double>(ms.begin(), ms.begin() + window));
  r.time_per_100_points_ms =
      r.points_first500 > 0 ? r.time_first500_mean_ms / r.points_first500 * 100.0 : std::nan("");

  const std::size_t stride = std::max<std::size_t>(1, calls.size() / kChartCallsPerRun);
  for (std::size_t i = 0; i < calls.size(); i += stride)
    r.call_sample.emplace_back(points[i], ms[i]);

  if (keep_trajectory) {
    r.trajectory = result.trajectory;
    r.crushed = s.score.crushed;
  }
  return r;
}

std::vector<RunRecord> run_grid(const BenchOptions& o, const std::vector<BenchJob>& jobs,
                                const RunFinished& on_finished) {
  std::size_t slots = 0;
  for (const auto& job : jobs) slots = std::max(slots, job.index + 1);
  std::vector<RunRecord> records(slots);
  std::atomic<std::size_t> next{0};
  std::mutex done_mutex;
  std::size_t done = 0;

  const auto worker = [&] {
    while (true) {
      const std::size_t i = next.fetch_add(1);
      if (i >= jobs.size()) return;
      const BenchJob& job = jobs[i];
      const std::string& algorithm = o.algorithms[job.algorithm];
      const BenchField& field = o.fields[job.field];
      RunRecord record;
      try {
        SimRunRequest request;
        request.graph = o.graph;
        request.field = field.spec;
        request.algorithm = algorithm;
        request.seed = job.seed;
        request.lanes = field.lanes ? field.lanes : o.lanes;
        request.max_time = o.max_time ? o.max_time : field.max_time;
        request.log_sink = std::make_shared<composition::MemorySink>();
        const StartPose start =
            o.start_jitter ? draw_start_pose(field.field, job.seed) : nominal_start(field.field);
        if (o.start_jitter) request.start = start.pose;
        const SimRunResult result = run_simulation(request);
        const bool stress = o.suite == BenchSuite::stress;
        record = make_record(algorithm, field.field.name, job.seed, result,
                             stress ? !result.summary.score.success : job.seed == o.first_seed);
        record.lanes_required = request.lanes ? static_cast<std::size_t>(*request.lanes) : 0;
        record.start = start.pose;
        record.start_along = start.along;
        record.start_offset = start.offset;
        record.start_yaw = start.yaw;
      } catch (const std::exception& e) {
        record = {};
        record.algorithm = algorithm;
        record.field = field.field.name;
        record.seed = job.seed;
        record.mse = std::nan("");
        record.final_state = "error";
        record.error = e.what();
      }
      std::lock_guard lock(done_mutex);
      records.at(job.index) = std::move(record);
      ++done;
      if (on_finished) on_finished(job, records[job.index], done);
    }
  };

  const unsigned threads =
      static_cast<unsigned>(std::min<std::size_t>(std::max(1U, o.jobs), jobs.size()));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  return records;
}

}  // namespace engrais::experiments
