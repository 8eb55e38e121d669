// What engrais-bench leaves in its output folder: runs.csv, report.md (the paper's five tables,
// ours next to theirs), trajectories_<field>.svg and time_vs_points.svg.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engrais/experiments/bench_grid.hpp"
#include "engrais/experiments/bench_options.hpp"
#include "engrais/experiments/bench_stats.hpp"

namespace engrais::experiments {

struct MachineInfo {
  std::string cpu_model;  // /proc/cpuinfo "model name"
  unsigned cores = 0;     // std::thread::hardware_concurrency
  std::string os;         // /etc/os-release PRETTY_NAME and uname
};
MachineInfo probe_machine();

struct ReportContext {
  std::string command_line;
  MachineInfo machine;
  double total_wall_s = 0.0;
  unsigned jobs = 1;
  std::vector<std::string> algorithms;  // table row order
  std::vector<std::string> fields;      // table column order (field names)
  int seeds = 0;
  std::uint64_t first_seed = 1;
  std::optional<double> max_time;
  std::optional<int> lanes;
  bool start_jitter = false;
};

// runs.csv: a header, then one row per run sorted by algorithm, field, seed. The columns that
// time something on the wall clock end in _ms or are wall_time_s; all others are reproducible.
std::string runs_csv(const std::vector<RunRecord>& records);

// Per algorithm (in `algorithms` order), fit of findlines ms against input points over every call.
std::map<std::string, PowerLawFit> fit_by_algorithm(const std::vector<RunRecord>& records);

std::string report_markdown(const std::vector<RunRecord>& records, const ReportContext& context);

// Scatter of the sampled calls, binned median line and fitted exponent per algorithm, log-log.
std::string time_vs_points_svg(const std::vector<RunRecord>& records,
                               const std::vector<std::string>& algorithms);

// Writes every file into `dir` (created); throws std::runtime_error on I/O error.
void write_bench_outputs(const std::filesystem::path& dir, const std::vector<RunRecord>& records,
                         const ReportContext& context, const std::vector<BenchField>& fields);

}  // namespace engrais::experiments
