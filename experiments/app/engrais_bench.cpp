// engrais-bench: the ENGRAIS paper's results tables over algorithm x field x seed simulated runs,
// run in parallel on the virtual clock. Exits 0 when every run finished (whether or not the robot
// succeeded), 1 when a run or an output failed, 2 on a bad command line.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <numeric>

#include "engrais/experiments/bench_grid.hpp"
#include "engrais/experiments/bench_options.hpp"
#include "engrais/experiments/bench_progress.hpp"
#include "engrais/experiments/bench_report.hpp"
#include "engrais/experiments/stress_report.hpp"

int main(int argc, char** argv) {
  using namespace engrais::experiments;
  BenchOptions options;
  try {
    ParsedBenchArgs parsed = parse_bench_args(std::vector<std::string>(argv, argv + argc));
    if (!parsed.options) {
      std::cout << parsed.help;
      return 0;
    }
    options = std::move(*parsed.options);
    std::error_code made;
    std::filesystem::create_directories(options.out_dir, made);
    if (made || !std::filesystem::is_directory(options.out_dir))
      throw BenchArgError("--out '" + options.out_dir.string() + "': cannot create the folder" +
                          (made ? ": " + made.message() : std::string()));
  } catch (const BenchArgError& e) {
    std::cerr << "engrais-bench: " << e.what() << "\n(see engrais-bench --help)\n";
    return 2;
  }

  try {
    const auto start = std::chrono::steady_clock::now();
    const std::vector<BenchJob> jobs = plan_jobs(options);
    const double total_cost = std::accumulate(
        jobs.begin(), jobs.end(), 0.0, [](double s, const BenchJob& j) { return s + j.cost; });
    std::fprintf(
        stderr,
        "engrais-bench: %zu runs (%zu algorithms x %zu fields x %d seeds) on %u threads%s\n",
        jobs.size(), options.algorithms.size(), options.fields.size(), options.seeds, options.jobs,
        options.start_jitter ? ", random start poses" : "");
    std::vector<RunRecord> records;
    {
      Progress progress(jobs.size(), total_cost, isatty(STDERR_FILENO) != 0);
      records =
          run_grid(options, jobs, [&](const BenchJob& job, const RunRecord& r, std::size_t done) {
            progress.finished(job, r, done);
          });
      progress.close();
    }
    ReportContext ctx;
    ctx.command_line = options.command_line;
    ctx.machine = probe_machine();
    ctx.total_wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ctx.jobs = options.jobs;
    ctx.algorithms = options.algorithms;
    for (const auto& f : options.fields) ctx.fields.push_back(f.field.name);
    ctx.seeds = options.seeds;
    ctx.first_seed = options.first_seed;
    ctx.max_time = options.max_time;
    ctx.lanes = options.lanes;
    ctx.start_jitter = options.start_jitter;
    if (options.suite == BenchSuite::stress) {
      write_stress_outputs(options.out_dir, records, ctx, options.fields);
    } else {
      write_bench_outputs(options.out_dir, records, ctx, options.fields);
    }

    std::size_t failed = 0, succeeded = 0;
    for (const auto& r : records) {
      failed += r.error.empty() ? 0 : 1;
      succeeded += r.success ? 1 : 0;
    }
    const auto out = std::filesystem::absolute(options.out_dir);
    std::fprintf(stderr, "engrais-bench: %zu/%zu runs succeeded%s in %.1f s; report: %s\n",
                 succeeded, records.size(),
                 failed ? (", " + std::to_string(failed) + " failed to run").c_str() : "",
                 ctx.total_wall_s, (out / "report.md").c_str());
    return failed ? 1 : 0;
  } catch (const std::exception& e) {
    std::cerr << "engrais-bench: error: " << e.what() << "\n";
    return 1;
  }
}
