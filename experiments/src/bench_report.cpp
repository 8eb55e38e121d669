#include "engrais/experiments/bench_report.hpp"

#include <sys/utsname.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "engrais/experiments/bench_paper.hpp"
#include "engrais/sim/run_outputs.hpp"
#include "report_text.hpp"

namespace engrais::experiments {

namespace {

using report_text::csv_exact;
using report_text::csv_number;
using report_text::csv_text;
using report_text::fmt;
using report_text::md_text;
using report_text::percent;
using report_text::sig;
using report_text::write_file;

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The records of one table cell (no errored runs); field empty: every field.
std::vector<const RunRecord*> cell(const std::vector<RunRecord>& records,
                                   const std::string& algorithm, const std::string& field) {
  std::vector<const RunRecord*> out;
  for (const auto& r : records)
    if (r.error.empty() && r.algorithm == algorithm && (field.empty() || r.field == field))
      out.push_back(&r);
  return out;
}

struct Spread {
  double mean = std::nan("");
  double min = std::nan("");
  double max = std::nan("");
  std::size_t n = 0;
};

template <typename Get>
Spread spread(const std::vector<const RunRecord*>& runs, Get get) {
  Spread s;
  double sum = 0.0;
  for (const RunRecord* r : runs) {
    const double v = get(*r);
    if (!std::isfinite(v)) continue;
    sum += v;
    s.min = s.n == 0 ? v : std::min(s.min, v);
    s.max = s.n == 0 ? v : std::max(s.max, v);
    ++s.n;
  }
  if (s.n > 0) s.mean = sum / static_cast<double>(s.n);
  return s;
}

struct NumericTable {
  PaperTable paper;
  std::string title;
  std::string unit;  // appended to our figure, e.g. " ms"
  double (*get)(const RunRecord&);
};

const std::string kAverage = "average";

}  // namespace

MachineInfo probe_machine() {
  MachineInfo m;
  m.cores = std::thread::hardware_concurrency();
  std::istringstream cpuinfo(read_file("/proc/cpuinfo"));
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos)
        m.cpu_model = line.substr(line.find_first_not_of(' ', colon + 1));
      break;
    }
  }
  if (m.cpu_model.empty()) m.cpu_model = "unknown CPU";
  std::istringstream release(read_file("/etc/os-release"));
  for (std::string line; std::getline(release, line);) {
    if (line.rfind("PRETTY_NAME=", 0) == 0) {
      m.os = line.substr(12);
      m.os.erase(std::remove(m.os.begin(), m.os.end(), '"'), m.os.end());
    }
  }
  utsname u{};
  if (uname(&u) == 0) {
    m.os += std::string(m.os.empty() ? "" : ", ") + u.sysname + " " + u.release + " " + u.machine;
  }
  return m;
}

std::string runs_csv(const std::vector<RunRecord>& records) {
  std::vector<const RunRecord*> sorted;
  for (const auto& r : records) sorted.push_back(&r);
  // Canonical order whatever the caller's: algorithm, field, seed.
  std::stable_sort(sorted.begin(), sorted.end(), [](const RunRecord* a, const RunRecord* b) {
    return std::tie(a->algorithm, a->field, a->seed) < std::tie(b->algorithm, b->field, b->seed);
  });
  std::string out =
      "algorithm,field,seed,success,crops_crushed,lanes_driven,lane_count,mse,mse_samples,"
      "findlines_calls,points_per_scan,points_first500,sim_time_s,final_state,error,"
      "final_reason,distance_m,start_x,start_y,start_yaw,time_mean_ms,time_median_ms,time_p99_ms,"
      "time_first500_mean_ms,time_per_100_points_ms,"
      "wall_time_s\n";
  for (const RunRecord* r : sorted) {
    out += csv_text(r->algorithm) + "," + csv_text(r->field) + "," + std::to_string(r->seed) + "," +
           (r->success ? "1" : "0") + "," + std::to_string(r->crops_crushed) + "," +
           std::to_string(r->lanes_driven) + "," + std::to_string(r->lane_count) + "," +
           csv_number(r->mse) + "," + std::to_string(r->mse_samples) + "," +
           std::to_string(r->findlines_calls) + "," + csv_number(r->points_per_scan) + "," +
           csv_number(r->points_first500) + "," + csv_number(r->sim_time_s) + "," +
           csv_text(r->final_state) + "," + csv_text(r->error) + "," + csv_text(r->final_reason) +
           "," + csv_number(r->distance_m) + "," + csv_exact(r->start.x) + "," +
           csv_exact(r->start.y) + "," + csv_exact(r->start.yaw) + "," +
           csv_number(r->time_mean_ms) + "," + csv_number(r->time_median_ms) + "," +
           csv_number(r->time_p99_ms) + "," + csv_number(r->time_first500_mean_ms) + "," +
           csv_number(r->time_per_100_points_ms) + "," + csv_number(r->wall_time_s) + "\n";
  }
  return out;
}

std::map<std::string, PowerLawFit> fit_by_algorithm(const std::vector<RunRecord>& records) {
  std::map<std::string, LogLogAccumulator> acc;
  std::vector<const RunRecord*> sorted;
  for (const auto& r : records) sorted.push_back(&r);
  std::stable_sort(sorted.begin(), sorted.end(), [](const RunRecord* a, const RunRecord* b) {
    return std::tie(a->algorithm, a->field, a->seed) < std::tie(b->algorithm, b->field, b->seed);
  });
  for (const RunRecord* r : sorted)
    if (r->error.empty()) acc[r->algorithm].merge(r->loglog);
  std::map<std::string, PowerLawFit> fits;
  for (const auto& [name, a] : acc) fits[name] = a.fit();
  return fits;
}

std::string report_markdown(const std::vector<RunRecord>& records, const ReportContext& ctx) {
  std::ostringstream md;
  const std::set<std::string> field_set(ctx.fields.begin(), ctx.fields.end());
  const bool paper_average =
      field_set == std::set<std::string>{"engrais1", "engrais2", "engrais3", "engrais4"};
  std::size_t errors = 0, runs = 0;
  for (const auto& r : records) {
    ++runs;
    errors += r.error.empty() ? 0 : 1;
  }

  md << "# Engrais bench: the ENGRAIS results tables (technical document, section 5.2)\n\n";
  md << "Each cell reads *Engrais's figure (the paper's figure)*, then the number of runs and the "
        "spread: a Wilson 95 % confidence interval for success rates, [min, max] over the runs "
        "for the other tables. The paper ran each cell 5 times.\n\n";
  md << "| | |\n|---|---|\n";
  md << "| algorithms | " << md_text([&] {
    std::string s;
    for (const auto& a : ctx.algorithms) s += (s.empty() ? "" : ", ") + a;
    return s;
  }())
     << " |\n";
  md << "| fields | " << md_text([&] {
    std::string s;
    for (const auto& f : ctx.fields) s += (s.empty() ? "" : ", ") + f;
    return s;
  }())
     << " |\n";
  md << "| seeds | " << ctx.seeds << " per cell (" << ctx.first_seed << " to "
     << ctx.first_seed + static_cast<std::uint64_t>(std::max(ctx.seeds, 1)) - 1 << ") |\n";
  md << "| runs | " << runs << (errors ? " (" + std::to_string(errors) + " failed to run)" : "")
     << " |\n";
  if (ctx.max_time) md << "| max simulated time per run | " << sig(*ctx.max_time) << " s |\n";
  if (ctx.lanes)
    md << "| lanes per run | " << *ctx.lanes
       << " (a run succeeds when it drives that many lanes without crushing a crop) |\n";
  if (ctx.start_jitter)
    md << "| start poses | random per run in lane 0: up to 3 m before its first plants, both "
          "wheels clear of its rows, turned up to 0.35 rad (each run's in runs.csv: start_x, "
          "start_y, start_yaw; failures below) |\n";
  md << "| machine | " << md_text(ctx.machine.cpu_model) << ", " << ctx.machine.cores << " cores; "
     << md_text(ctx.machine.os) << " |\n";
  md << "| parallel runs | " << ctx.jobs << " |\n";
  md << "| total wall time | " << fmt("%.1f", ctx.total_wall_s) << " s |\n";
  md << "| command | `" << md_text(ctx.command_line) << "` |\n\n";

  if (ctx.start_jitter) {
    std::string failed;
    for (const auto& r : records) {
      if (r.success && r.error.empty()) continue;
      failed += "| " + r.algorithm + " | " + r.field + " | " + std::to_string(r.seed) + " | " +
                fmt("%.2f", r.start.x) + ", " + fmt("%.2f", r.start.y) + ", " +
                fmt("%.3f", r.start.yaw) + " | " + std::to_string(r.crops_crushed) + " | " +
                std::to_string(r.lanes_driven) + "/" + std::to_string(r.lane_count) + " | " +
                md_text(r.final_state + (r.final_reason.empty() ? "" : ": " + r.final_reason)) +
                " |\n";
    }
    md << "**Failed runs and their start poses** (x, y, yaw in the field frame): "
       << (failed.empty() ? std::string("none.\n\n")
                          : "\n\n| algorithm | field | seed | start | crushed | lanes | final "
                            "state |\n|---|---|---|---|---|---|---|\n" +
                                failed + "\n");
  }

  md << "**How it was measured.** Execution times time `findlines` alone, on the wall clock, as "
        "the paper does; the runs themselves proceed on a virtual clock, so running several at "
        "once or on another machine changes the times but not the trajectories, success, MSE or "
        "point counts (same seed, same run). As in the paper, the number of points and the "
        "execution times are averaged over the first "
     << kPaperWindowCalls
     << " findlines calls of a run (both lidars), when the lidars still see whole rows; "
        "`runs.csv` also has whole-run figures. A run succeeds when the robot drives every lane "
        "end to end without a crop under a wheel (the paper judged this by eye on its plots). "
        "The MSE is the squared lateral distance of the true pose from the nominal lane centre, in "
        "lanes, at least 1 m from either end of the rows.\n\n";
  md << "Caveats on the paper's figures: its scripts never passed `world:=` to the launch file, "
        "so all four of its columns may in fact come from the easy field; its RGOPPNI MSE "
        "average is printed 0.2 although its row averages 1.5E-2 (copied as printed).\n\n";

  // Table 1: success.
  const auto header = [&](const std::string& title) {
    md << "## " << title << "\n\n| Algorithm |";
    for (const auto& f : ctx.fields) md << " " << md_text(f) << " |";
    md << " Average |\n|---|";
    for (std::size_t i = 0; i <= ctx.fields.size(); ++i) md << "---|";
    md << "\n";
  };
  const auto paper_of = [&](PaperTable t, const std::string& a, const std::string& f) {
    if (f == kAverage && !paper_average) return std::optional<double>{};
    return paper_value(t, a, f);
  };

  header("1. Success rate");
  for (const auto& a : ctx.algorithms) {
    md << "| " << md_text(a) << " |";
    for (std::size_t i = 0; i <= ctx.fields.size(); ++i) {
      const std::string f = i < ctx.fields.size() ? ctx.fields[i] : kAverage;
      const auto runs_here = cell(records, a, f == kAverage ? "" : f);
      std::size_t ok = 0;
      for (const RunRecord* r : runs_here) ok += r->success ? 1 : 0;
      const auto paper = paper_of(PaperTable::kSuccess, a, f);
      if (runs_here.empty()) {
        md << " n/a |";
        continue;
      }
      const Interval ci = wilson_interval(ok, runs_here.size());
      md << " " << percent(static_cast<double>(ok) / static_cast<double>(runs_here.size()))
         << (paper ? " (paper " + percent(*paper) + ")" : "") << "<br>" << ok << "/"
         << runs_here.size() << ", CI [" << fmt("%.0f", ci.low * 100) << ", "
         << fmt("%.0f", ci.high * 100) << "] % |";
    }
    md << "\n";
  }
  md << "\n";

  const std::vector<NumericTable> tables{
      {PaperTable::kMse, "2. Mean squared error (m^2)", "",
       [](const RunRecord& r) { return r.mse; }},
      {PaperTable::kPoints, "3. Average number of points (first 500 calls)", "",
       [](const RunRecord& r) { return r.points_first500; }},
      {PaperTable::kTimeMs, "4. Average execution time (ms, first 500 calls)", "",
       [](const RunRecord& r) { return r.time_first500_mean_ms; }},
      {PaperTable::kTimePer100Ms, "5. Execution time per 100 points (ms)", "",
       [](const RunRecord& r) { return r.time_per_100_points_ms; }},
  };
  for (const auto& t : tables) {
    header(t.title);
    for (const auto& a : ctx.algorithms) {
      md << "| " << md_text(a) << " |";
      std::vector<double> field_means;
      for (std::size_t i = 0; i <= ctx.fields.size(); ++i) {
        const bool avg = i == ctx.fields.size();
        const std::string f = avg ? kAverage : ctx.fields[i];
        const Spread s = spread(cell(records, a, avg ? "" : f), t.get);
        // The paper's average column is the mean of its field columns; so is ours.
        double value = s.mean;
        if (avg) {
          double sum = 0.0;
          std::size_t n = 0;
          for (double m : field_means)
            if (std::isfinite(m)) sum += m, ++n;
          value = n ? sum / static_cast<double>(n) : std::nan("");
        } else {
          field_means.push_back(s.mean);
        }
        const auto paper = paper_of(t.paper, a, f);
        if (s.n == 0) {
          md << " n/a" << (paper ? " (paper " + sig(*paper) + ")" : "") << " |";
          continue;
        }
        md << " " << sig(value) << t.unit << (paper ? " (paper " + sig(*paper) + ")" : "")
           << "<br>n=" << s.n << ", [" << sig(s.min) << ", " << sig(s.max) << "] |";
      }
      md << "\n";
    }
    md << "\n";
  }

  md << "## Growth of findlines time with the number of points\n\n";
  md << "The paper argues that Pearl and Ruby grow super-linearly (probably O(n^2)) and the "
        "genetic variants linearly. Fit of time = c * n^k by least squares on log t against "
        "log n, over every findlines call with at least "
     << fmt("%.0f", kFitMinPoints)
     << " points of every run (all fields); see `time_vs_points.svg`.\n\n";
  md << "| Algorithm | k | c (ms at n = 1) | R^2 (log-log) | calls |\n|---|---|---|---|---|\n";
  const auto fits = fit_by_algorithm(records);
  for (const auto& a : ctx.algorithms) {
    const auto it = fits.find(a);
    if (it == fits.end() || !it->second.ok()) {
      md << "| " << md_text(a) << " | n/a | n/a | n/a | "
         << (it == fits.end() ? 0 : it->second.samples) << " |\n";
      continue;
    }
    const PowerLawFit& f = it->second;
    md << "| " << md_text(a) << " | " << fmt("%.2f", f.k) << " | " << sig(f.c) << " | "
       << fmt("%.2f", f.r2) << " | " << f.samples << " |\n";
  }
  md << "\n";

  md << "## Cost of a run\n\n";
  md << "Wall time per run (all fields; several runs share the machine's cores) and the share of "
        "it spent in findlines (sum of its call times over the run's wall time).\n\n";
  md << "| Algorithm | runs | wall s per run (mean) | [min, max] | findlines share |\n"
        "|---|---|---|---|---|\n";
  for (const auto& a : ctx.algorithms) {
    const auto runs_here = cell(records, a, "");
    const Spread wall = spread(runs_here, [](const RunRecord& r) { return r.wall_time_s; });
    double findlines_s = 0.0, wall_s = 0.0;
    for (const RunRecord* r : runs_here) {
      if (std::isfinite(r->time_mean_ms))
        findlines_s += r->time_mean_ms * static_cast<double>(r->findlines_calls) / 1e3;
      wall_s += r->wall_time_s;
    }
    md << "| " << md_text(a) << " | " << runs_here.size() << " | " << sig(wall.mean) << " | ["
       << sig(wall.min) << ", " << sig(wall.max) << "] | "
       << (wall_s > 0 ? percent(findlines_s / wall_s) : std::string("n/a")) << " |\n";
  }
  md << "\n";

  std::vector<const RunRecord*> failed;
  for (const auto& r : records)
    if (!r.success) failed.push_back(&r);
  md << "## Runs that did not succeed\n\n";
  if (failed.empty()) {
    md << "None.\n\n";
  } else {
    md << "| algorithm | field | seed | lanes driven | crops crushed | final state |\n"
          "|---|---|---|---|---|---|\n";
    constexpr std::size_t kMaxListed = 60;
    for (std::size_t i = 0; i < std::min(failed.size(), kMaxListed); ++i) {
      const RunRecord& r = *failed[i];
      md << "| " << md_text(r.algorithm) << " | " << md_text(r.field) << " | " << r.seed << " | "
         << r.lanes_driven << "/" << r.lane_count << " | " << r.crops_crushed << " | "
         << md_text(r.error.empty() ? r.final_state : "error: " + r.error) << " |\n";
    }
    if (failed.size() > kMaxListed)
      md << "\n... and " << failed.size() - kMaxListed << " more (see `runs.csv`).\n";
    md << "\n";
  }

  md << "## Files\n\n- `runs.csv`: one row per run\n";
  for (const auto& f : ctx.fields)
    md << "- `trajectories_" << md_text(f) << ".svg`: every algorithm on " << md_text(f)
       << ", seed " << ctx.first_seed << "\n";
  md << "- `time_vs_points.svg`: findlines time against input points\n";
  return md.str();
}

namespace {

const char* colour(std::size_t i) {
  static const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                   "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  return kColours[i % (sizeof kColours / sizeof kColours[0])];
}

struct LogAxis {
  double lo = 0.0, hi = 1.0;  // log10 bounds
  double px0 = 0.0, px1 = 1.0;
  double map(double v) const { return px0 + (std::log10(v) - lo) / (hi - lo) * (px1 - px0); }
};

std::string tick_label(double v) {
  if (v >= 1.0 && v < 1e5) return fmt("%.0f", v);
  if (v >= 0.001 && v < 1.0) return fmt("%g", v);
  return fmt("%.0e", v);
}

}  // namespace

std::string time_vs_points_svg(const std::vector<RunRecord>& records,
                               const std::vector<std::string>& algorithms) {
  constexpr double kW = 900, kH = 600, kLeft = 80, kRight = 200, kTop = 50, kBottom = 60;
  std::vector<std::vector<std::pair<double, double>>> samples(algorithms.size());
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (std::size_t a = 0; a < algorithms.size(); ++a) {
    for (const RunRecord* r : cell(records, algorithms[a], "")) {
      for (const auto& [n, t] : r->call_sample) {
        if (!(n > 0) || !(t > 0)) continue;
        samples[a].emplace_back(n, t);
        xmin = std::min(xmin, n), xmax = std::max(xmax, n);
        ymin = std::min(ymin, t), ymax = std::max(ymax, t);
      }
    }
  }
  if (!(xmin <= xmax)) xmin = 1, xmax = 100, ymin = 0.01, ymax = 10;
  LogAxis ax{std::floor(std::log10(xmin)), std::ceil(std::log10(xmax)), kLeft, kW - kRight};
  LogAxis ay{std::floor(std::log10(ymin)), std::ceil(std::log10(ymax)), kH - kBottom, kTop};
  if (ax.hi <= ax.lo) ax.hi = ax.lo + 1;
  if (ay.hi <= ay.lo) ay.hi = ay.lo + 1;

  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kW << "\" height=\"" << kH
    << "\" viewBox=\"0 0 " << kW << " " << kH
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  s << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s << "<text x=\"" << kW / 2
    << "\" y=\"25\" text-anchor=\"middle\" font-size=\"14\">findlines "
       "time against input points (log-log; dots: sampled calls, solid: binned median, dashed: fit "
       "c n^k)</text>\n";
  // Grid and ticks: decades labelled, 2 and 5 as minor ticks.
  for (double d = ax.lo; d <= ax.hi + 1e-9; ++d) {
    for (double m : {1.0, 2.0, 5.0}) {
      const double v = m * std::pow(10.0, d);
      if (std::log10(v) > ax.hi + 1e-9) break;
      const double x = ax.map(v);
      s << "<line x1=\"" << x << "\" y1=\"" << kTop << "\" x2=\"" << x << "\" y2=\"" << kH - kBottom
        << "\" stroke=\"" << (m == 1.0 ? "#ccc" : "#eee") << "\"/>\n";
      s << "<text x=\"" << x << "\" y=\"" << kH - kBottom + 16 << "\" text-anchor=\"middle\""
        << (m == 1.0 ? "" : " fill=\"#888\" font-size=\"10\"") << ">" << tick_label(v)
        << "</text>\n";
    }
  }
  for (double d = ay.lo; d <= ay.hi + 1e-9; ++d) {
    for (double m : {1.0, 2.0, 5.0}) {
      const double v = m * std::pow(10.0, d);
      if (std::log10(v) > ay.hi + 1e-9) break;
      const double y = ay.map(v);
      s << "<line x1=\"" << kLeft << "\" y1=\"" << y << "\" x2=\"" << kW - kRight << "\" y2=\"" << y
        << "\" stroke=\"" << (m == 1.0 ? "#ccc" : "#eee") << "\"/>\n";
      s << "<text x=\"" << kLeft - 6 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\""
        << (m == 1.0 ? "" : " fill=\"#888\" font-size=\"10\"") << ">" << tick_label(v)
        << "</text>\n";
    }
  }
  s << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << kW - kLeft - kRight
    << "\" height=\"" << kH - kTop - kBottom << "\" fill=\"none\" stroke=\"black\"/>\n";
  s << "<text x=\"" << (kLeft + kW - kRight) / 2 << "\" y=\"" << kH - 15
    << "\" text-anchor=\"middle\">input points per call</text>\n";
  s << "<text transform=\"translate(20 " << (kTop + kH - kBottom) / 2
    << ") rotate(-90)\" text-anchor=\"middle\">findlines wall time per call (ms)</text>\n";

  const auto fits = fit_by_algorithm(records);
  constexpr int kBins = 24;
  constexpr std::size_t kScatterPerAlgorithm = 600;
  for (std::size_t a = 0; a < algorithms.size(); ++a) {
    const auto& pts = samples[a];
    const std::size_t stride = std::max<std::size_t>(1, pts.size() / kScatterPerAlgorithm);
    s << "<g fill=\"" << colour(a) << "\" fill-opacity=\"0.25\">\n";
    for (std::size_t i = 0; i < pts.size(); i += stride)
      s << "<circle cx=\"" << fmt("%.1f", ax.map(pts[i].first)) << "\" cy=\""
        << fmt("%.1f", ay.map(pts[i].second)) << "\" r=\"1.6\"/>\n";
    s << "</g>\n";
    std::vector<std::vector<double>> bins(kBins);
    for (const auto& [n, t] : pts) {
      const int b = std::clamp(static_cast<int>((std::log10(n) - ax.lo) / (ax.hi - ax.lo) * kBins),
                               0, kBins - 1);
      bins[static_cast<std::size_t>(b)].push_back(t);
    }
    std::string line;
    for (int b = 0; b < kBins; ++b) {
      auto& v = bins[static_cast<std::size_t>(b)];
      if (v.size() < 5) continue;
      const double centre = std::pow(10.0, ax.lo + (b + 0.5) * (ax.hi - ax.lo) / kBins);
      line += fmt("%.1f", ax.map(centre)) + "," + fmt("%.1f", ay.map(percentile(v, 0.5))) + " ";
    }
    if (!line.empty())
      s << "<polyline points=\"" << line << "\" fill=\"none\" stroke=\"" << colour(a)
        << "\" stroke-width=\"2.5\"/>\n";
    const auto fit = fits.find(algorithms[a]);
    if (fit != fits.end() && fit->second.ok() && !pts.empty()) {
      double n0 = pts.front().first, n1 = n0;
      for (const auto& p : pts) n0 = std::min(n0, p.first), n1 = std::max(n1, p.first);
      const auto y_at = [&](double n) {
        return std::clamp(ay.map(fit->second.c * std::pow(n, fit->second.k)), kTop, kH - kBottom);
      };
      s << "<line x1=\"" << fmt("%.1f", ax.map(n0)) << "\" y1=\"" << fmt("%.1f", y_at(n0))
        << "\" x2=\"" << fmt("%.1f", ax.map(n1)) << "\" y2=\"" << fmt("%.1f", y_at(n1))
        << "\" stroke=\"" << colour(a) << "\" stroke-width=\"1.2\" stroke-dasharray=\"6 4\"/>\n";
    }
    std::string label = algorithms[a];
    if (fit != fits.end() && fit->second.ok()) label += " (k = " + fmt("%.2f", fit->second.k) + ")";
    const double ly = kTop + 10 + 22.0 * static_cast<double>(a);
    s << "<line x1=\"" << kW - kRight + 15 << "\" y1=\"" << ly << "\" x2=\"" << kW - kRight + 40
      << "\" y2=\"" << ly << "\" stroke=\"" << colour(a) << "\" stroke-width=\"2.5\"/>\n";
    s << "<text x=\"" << kW - kRight + 46 << "\" y=\"" << ly + 4 << "\">" << label << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

void write_bench_outputs(const std::filesystem::path& dir, const std::vector<RunRecord>& records,
                         const ReportContext& ctx, const std::vector<BenchField>& fields) {
  std::filesystem::create_directories(dir);
  write_file(dir / "runs.csv", runs_csv(records));
  write_file(dir / "report.md", report_markdown(records, ctx));
  write_file(dir / "time_vs_points.svg", time_vs_points_svg(records, ctx.algorithms));
  for (const auto& f : fields) {
    std::vector<sim::PlotTrajectory> paths;
    for (const auto& a : ctx.algorithms) {
      for (const auto& r : records) {
        if (r.algorithm != a || r.field != f.field.name || r.seed != ctx.first_seed) continue;
        if (!r.error.empty()) continue;
        paths.push_back({a + (r.success ? "" : " (failure)"), r.trajectory, r.crushed});
      }
    }
    std::string stem = f.field.name;
    for (auto& c : stem)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
    sim::write_trajectories_svg(
        dir / ("trajectories_" + stem + ".svg"), f.field, paths,
        f.field.name + " - seed " + std::to_string(ctx.first_seed) + " - every algorithm");
  }
}

}  // namespace engrais::experiments
