// engrais-bench's command line: which algorithms, fields and seeds to run, where to write, how
// many runs at once. Parsing validates everything a run would reject later (unknown algorithm or
// field, seeds < 1), so a bad grid fails in the first millisecond instead of after an hour.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "engrais/sim/field.hpp"

namespace engrais::experiments {

// A bad command line; engrais-bench prints what() and exits 2.
class BenchArgError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct BenchField {
  std::string spec;  // as given: engrais1..4 or a CSV path
  sim::Field field;  // loaded, to validate it and to draw it; field.name labels it everywhere
  // The stress suite's: the field's own run seed and lanes to drive (unset: the grid's).
  std::optional<std::uint64_t> seed;
  std::optional<int> lanes;
  std::optional<double> max_time;  // s: twice the lanes' length at 0.2 m/s plus headlands
};

// The stress suite draws its fields from the parametric family (generated:family:SEED).
enum class BenchSuite { paper, stress };
inline constexpr int kDefaultStressFields = 200;

struct BenchOptions {
  std::filesystem::path out_dir;
  std::vector<std::string> algorithms;
  std::vector<BenchField> fields;
  int seeds = 20;
  std::uint64_t first_seed = 1;
  unsigned jobs = 1;  // resolved: never 0
  std::optional<double> max_time;
  std::optional<int> lanes;
  std::filesystem::path graph;  // empty: launch_cfg/sim.yaml
  std::string command_line;     // as typed, shell-quoted, for the report
  BenchSuite suite = BenchSuite::paper;
  bool start_jitter = false;  // a random start pose per run (start_pose.hpp)

  std::size_t run_count() const {
    return algorithms.size() * fields.size() * static_cast<std::size_t>(seeds);
  }
};

// The six algorithms and the four paper fields, in the paper's table order.
const std::vector<std::string>& default_bench_algorithms();
const std::vector<std::string>& default_bench_fields();

// Folder the paper fields are looked up in (launch_cfg/fields).
std::filesystem::path bench_fields_dir();

struct ParsedBenchArgs {
  std::optional<BenchOptions> options;  // empty when --help was asked for
  std::string help;                     // the usage text when options is empty
};

// argv[0] included. Throws BenchArgError for anything wrong, naming the option and the value.
ParsedBenchArgs parse_bench_args(const std::vector<std::string>& args);

// "a,b,c" -> {"a","b","c"}; an empty item ("a,,b", "") is a BenchArgError naming `option`.
std::vector<std::string> split_list(const std::string& text, const std::string& option);

// Joins arguments into one line a shell would split back the same way.
std::string shell_join(const std::vector<std::string>& args);

}  // namespace engrais::experiments
