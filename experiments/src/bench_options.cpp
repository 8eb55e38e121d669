#include "engrais/experiments/bench_options.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <set>
#include <thread>

#include "engrais/composition/clock.hpp"
#include "engrais/composition/data_path.hpp"
#include "engrais/findlines/line_extractor.hpp"
#include "engrais/findlines/pcl_ransac.hpp"

namespace engrais::experiments {

const std::vector<std::string>& default_bench_algorithms() {
  static const std::vector<std::string> names{"pearl", "ruby",   "ruby-genetic",
                                              "rgop",  "rgoppn", "rgoppni"};
  return names;
}

const std::vector<std::string>& default_bench_fields() {
  static const std::vector<std::string> names{"engrais1", "engrais2", "engrais3", "engrais4"};
  return names;
}

std::filesystem::path bench_fields_dir() {
  return composition::data_path("launch_cfg/fields");
}

std::vector<std::string> split_list(const std::string& text, const std::string& option) {
  std::vector<std::string> items;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = text.find(',', begin);
    std::string item = text.substr(begin, comma == std::string::npos ? comma : comma - begin);
    if (item.empty())
      throw BenchArgError(option + " '" + text + "': empty item in the comma-separated list");
    items.push_back(std::move(item));
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return items;
}

std::string shell_join(const std::vector<std::string>& args) {
  std::string line;
  for (const auto& a : args) {
    if (!line.empty()) line += ' ';
    const bool plain = !a.empty() && std::all_of(a.begin(), a.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) ||
             std::string_view("-_./,=:+@%").find(c) != std::string_view::npos;
    });
    if (plain) {
      line += a;
      continue;
    }
    line += '\'';
    for (char c : a) line += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += '\'';
  }
  return line;
}

namespace {

std::string known_algorithms() {
  std::string names;
  for (auto name : findlines::algorithm_names())
    names += (names.empty() ? "" : ", ") + std::string(name);
  if (!findlines::pcl_ransac_available()) names += "; pcl-ransac needs a build with PCL";
  return names;
}

}  // namespace

ParsedBenchArgs parse_bench_args(const std::vector<std::string>& args) {
  CLI::App app{
      "engrais-bench: runs every algorithm x field x seed in the simulator (virtual clock, in "
      "parallel) and writes the ENGRAIS paper's five result tables with ours next to theirs",
      args.empty() ? "engrais-bench" : args.front()};
  std::string out, algorithms, fields, graph;
  int seeds = 20;
  long long first_seed = 1;
  long long jobs = 0;
  double max_time = 0.0;
  int lanes = 0;
  std::string suite;
  bool start_jitter = false;
  app.add_option("--suite", suite,
                 "'stress': N fields drawn from the parametric field family "
                 "(generated:family:SEED, seeds --first-seed .. +N-1), one run per algorithm and "
                 "field with the field's seed, every lane of each field, random start poses; "
                 "report.md and runs.csv give distance per failure and every failure's cause");
  app.add_flag("--start-jitter,!--no-start-jitter", start_jitter,
               "draw a start pose per run in the first lane: up to 3 m before its first plants, "
               "off centre with both wheels clear of its rows, turned up to 0.35 rad (on by "
               "default with --suite stress)");
  app.add_option("--out", out, "output folder (runs.csv, report.md, SVG plots)")->required();
  app.add_option("--algorithms", algorithms,
                 "comma-separated list of " + known_algorithms() +
                     " (default: pearl,ruby,ruby-genetic,rgop,rgoppn,rgoppni, the paper's six)");
  app.add_option(
      "--fields", fields,
      "comma-separated engrais1..engrais4, CSV paths, generated:engraisN[:SEED] (a new field "
      "drawn with paper field N's rule) or generated:family[:SEED] (default: "
      "engrais1,...,engrais4); with --suite stress: the number of fields (default 200)");
  app.add_option("--seeds", seeds, "runs per algorithm and field")->capture_default_str();
  app.add_option("--first-seed", first_seed,
                 "seed of the first run; then +1, +2, ... (--suite stress: of the first field)")
      ->capture_default_str();
  app.add_option("--jobs", jobs, "runs at once (default: the number of cores)");
  app.add_option("--max-time", max_time,
                 "seconds of simulated time per run at most (default: the graph's)");
  app.add_option("--lanes", lanes,
                 "lanes to drive per run (default: the graph's, 5; --suite stress: every lane of "
                 "the field, at most this many)");
  app.add_option("--graph", graph, "simulation graph (default: launch_cfg/sim.yaml)");

  std::vector<std::string> rest(args.begin() + (args.empty() ? 0 : 1), args.end());
  std::reverse(rest.begin(), rest.end());  // CLI11 takes a reversed vector
  try {
    app.parse(rest);
  } catch (const CLI::CallForHelp&) {
    return {std::nullopt, app.help()};
  } catch (const CLI::CallForAllHelp&) {
    return {std::nullopt, app.help()};
  } catch (const CLI::ParseError& e) {
    throw BenchArgError(e.what());
  }

  BenchOptions o;
  // The command as a reader can run it anywhere: the program by its name and the output folder
  // as OUT, not this machine's paths.
  std::vector<std::string> shown = args;
  if (!shown.empty()) shown[0] = std::filesystem::path(shown[0]).filename().string();
  for (std::size_t i = 1; i < shown.size(); ++i) {
    if (shown[i] == "--out" && i + 1 < shown.size())
      shown[++i] = "OUT";
    else if (shown[i].rfind("--out=", 0) == 0)
      shown[i] = "--out=OUT";
  }
  o.command_line = shell_join(shown);
  o.out_dir = out;
  if (o.out_dir.empty()) throw BenchArgError("--out: empty folder name");
  o.graph = graph;

  o.algorithms =
      algorithms.empty() ? default_bench_algorithms() : split_list(algorithms, "--algorithms");
  std::set<std::string> seen;
  for (const auto& a : o.algorithms) {
    const auto names = findlines::algorithm_names();
    if (std::find(names.begin(), names.end(), a) == names.end())
      throw BenchArgError("--algorithms: unknown algorithm '" + a +
                          "' (known: " + known_algorithms() + ")");
    if (!seen.insert(a).second) throw BenchArgError("--algorithms: '" + a + "' given twice");
  }

  if (suite == "stress") {
    o.suite = BenchSuite::stress;
  } else if (!suite.empty()) {
    throw BenchArgError("--suite '" + suite + "': unknown suite (known: stress)");
  }
  o.start_jitter = app.count("--start-jitter") + app.count("--no-start-jitter") > 0
                       ? start_jitter
                       : o.suite == BenchSuite::stress;

  seen.clear();
  std::vector<std::string> specs;
  if (o.suite == BenchSuite::stress) {
    if (app.count("--seeds"))
      throw BenchArgError("--seeds: --suite stress runs each field once, with the field's seed");
    long long count = kDefaultStressFields;
    if (!fields.empty()) {
      const char* end = fields.data() + fields.size();
      const auto [ptr, ec] = std::from_chars(fields.data(), end, count);
      if (ec != std::errc{} || ptr != end || count < 1)
        throw BenchArgError("--fields '" + fields +
                            "': with --suite stress, the number of fields (at least 1)");
    }
    if (first_seed < 0)
      throw BenchArgError("--first-seed " + std::to_string(first_seed) + ": must be >= 0");
    for (long long i = 0; i < count; ++i)
      specs.push_back("generated:family:" + std::to_string(first_seed + i));
    seeds = 1;
  } else {
    specs = fields.empty() ? default_bench_fields() : split_list(fields, "--fields");
  }
  for (const auto& spec : specs) {
    BenchField f;
    f.spec = spec;
    try {
      f.field = sim::load_field(spec, bench_fields_dir());
    } catch (const sim::FieldError& e) {
      throw BenchArgError("--fields: '" + spec + "': " + e.what());
    } catch (const std::exception& e) {
      throw BenchArgError("--fields: '" + spec + "': " + e.what());
    }
    if (!seen.insert(f.field.name).second)
      throw BenchArgError("--fields: two fields are named '" + f.field.name +
                          "' (the name labels the tables and plots; rename one file)");
    if (o.suite == BenchSuite::stress) {
      f.seed = static_cast<std::uint64_t>(first_seed) + o.fields.size();
      f.lanes = f.field.layout.lane_count();
      if (app.count("--lanes")) f.lanes = std::min(*f.lanes, lanes);
      // The graph's 30 minutes cannot drive eleven 60 m lanes; a run gets twice what the lanes
      // and their headland turns take at 0.2 m/s, and fails on the time limit past that.
      const auto& layout = f.field.layout;
      f.max_time = 60.0 + 2.0 * *f.lanes * (layout.crop_x_max - layout.crop_x_min + 6.0) / 0.2;
    }
    o.fields.push_back(std::move(f));
  }

  if (seeds < 1) throw BenchArgError("--seeds " + std::to_string(seeds) + ": must be at least 1");
  o.seeds = seeds;
  // Each run is a job held in memory from the start; a million is weeks of CPU, so more is a typo.
  if (o.run_count() > 1'000'000)
    throw BenchArgError("--seeds " + std::to_string(seeds) + ": " + std::to_string(o.run_count()) +
                        " runs in all, more than the 1000000 a grid may hold");
  if (first_seed < 0)
    throw BenchArgError("--first-seed " + std::to_string(first_seed) + ": must be >= 0");
  o.first_seed = static_cast<std::uint64_t>(first_seed);

  if (app.count("--jobs") && jobs < 1)
    throw BenchArgError("--jobs " + std::to_string(jobs) + ": must be at least 1");
  const unsigned cores = std::max(1U, std::thread::hardware_concurrency());
  o.jobs = jobs > 0 ? static_cast<unsigned>(std::min<long long>(jobs, 1024)) : cores;

  if (app.count("--max-time")) {
    if (!(max_time > 0.0) || !(max_time <= composition::kMaxDurationSeconds))
      throw BenchArgError("--max-time " + std::to_string(max_time) +
                          ": must be positive seconds, at most 1e9");
    o.max_time = max_time;
  }
  if (app.count("--lanes")) {
    if (lanes < 1) throw BenchArgError("--lanes " + std::to_string(lanes) + ": must be at least 1");
    for (const auto& f : o.fields) {
      if (lanes > f.field.layout.lane_count())
        throw BenchArgError("--lanes " + std::to_string(lanes) + ": field '" + f.field.name +
                            "' has " + std::to_string(f.field.layout.lane_count()) + " lanes");
    }
    o.lanes = lanes;
  }
  if (!o.graph.empty() && !std::filesystem::exists(o.graph))
    throw BenchArgError("--graph '" + o.graph.string() + "': no such file");
  return {std::move(o), {}};
}

}  // namespace engrais::experiments
