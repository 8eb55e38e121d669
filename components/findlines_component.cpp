// engrais::Findlines: points of one lidar in, crop rows (y = a x + b, lidar frame) out. Usable on
// either lidar; the algorithm and its tuning come from the graph file.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engrais/components/conversions.hpp"
#include "engrais/components/diagnostics.hpp"
#include "engrais/components/type_names.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/parameter_table.hpp"
#include "engrais/findlines/line_extractor.hpp"
#include "engrais/findlines/repeat.hpp"
#include "engrais/msgs/engrais_msgs.hpp"

namespace engrais::components {

using composition::Context;
using composition::Parameters;

namespace {

using composition::ParameterDoc;
using composition::ParameterTable;
using composition::Range;

const std::vector<std::pair<std::string, findlines::Labelling>> kLabellings{
    {"greedy", findlines::Labelling::kGreedy},
    {"alpha_expansion", findlines::Labelling::kAlphaExpansion}};

// Every field of findlines::Params. The ranges are the ones Params::validate() enforces, so that
// --describe can show them; validate() still runs after the read, as the algorithm's contract.
ParameterTable<findlines::Params> tuning_table() {
  using P = findlines::Params;
  ParameterTable<P> t;
  t.integer<std::size_t>("samples_per_model", &P::samples_per_model, Range::at_least(2), "points",
                         "points drawn to seed one candidate line");
  t.integer<std::size_t>("max_iterations", &P::max_iterations, Range::at_least(1), "",
                         "iterations of one call");
  t.integer<std::size_t>("stall_iterations", &P::stall_iterations, Range::any(), "",
                         "end after this many iterations that do not lower the energy (0: off)");
  t.integer<std::size_t>("divide_factor", &P::divide_factor, Range::at_least(1), "",
                         "floor(outliers / divide_factor) new candidates per iteration");
  t.number("outlier_penalty", &P::outlier_penalty, Range::at_least(0), "",
           "energy of one point labelled outlier");
  t.number("outlier_distance", &P::outlier_distance, Range::above(0), "m",
           "a point may join a line only closer than this");
  t.number("zeta", &P::zeta, Range::above(0), "m", "kernel width of the pair penalty w_pq");
  t.number("lambda", &P::lambda, Range::at_least(0), "", "weight of the pair penalty");
  t.number("same_slope_threshold", &P::same_slope_threshold, Range::at_least(0), "",
           "slopes closer than this are one line (fusion) or parallel");
  t.number("same_intercept_threshold", &P::same_intercept_threshold, Range::at_least(0), "m",
           "intercepts closer than this are one line (fusion)");
  t.number("worst_energy_size_ratio", &P::worst_energy_size_ratio, Range::above(0), "",
           "a model is erased when energy / (points * parallels) reaches this");
  t.integer<std::size_t>("min_model_points", &P::min_model_points, Range::at_least(2), "points",
                         "models with fewer points die");
  t.integer<std::size_t>("population_size", &P::population_size, Range::closed(1, 64), "",
                         "candidates after each (re)population");
  t.integer<std::size_t>("keep_best", &P::keep_best, Range::at_least(1), "",
                         "the fittest kept at least");
  t.number("keep_fraction", &P::keep_fraction, Range::closed(0, 1), "",
           "keep max(floor(keep_fraction * count), keep_best) fittest");
  t.number("fitness_energy_weight", &P::fitness_energy_weight, Range::at_least(0), "",
           "weight of the energy in the fitness (b^2 + w E) / (p n^2)");
  t.number("stem_radius", &P::stem_radius, Range::at_least(0), "m",
           "each return is pushed away from the sensor by pi/4 of it (0: off)");
  t.number("cluster_epsilon", &P::cluster_epsilon, Range::at_least(0), "m",
           "consecutive points closer than this are one object's (centre-of-mass clustering)");
  t.integer<std::size_t>("neighbourhood_k", &P::neighbourhood_k, Range::closed(1, 16), "",
                         "symmetric k nearest neighbours of the pair penalty");
  t.integer<std::size_t>("neighbourhood_scan_order", &P::neighbourhood_scan_order, Range::any(), "",
                         "plus this many next points in scan order");
  t.choice("raw_labelling", &P::raw_labelling, kLabellings,
           "labelling of raw points (pearl, ruby, ruby-genetic)");
  t.choice("clustered_labelling", &P::clustered_labelling, kLabellings,
           "labelling of clustered points (rgop, rgoppn)");
  t.integer<std::size_t>("alpha_max_cycles", &P::alpha_max_cycles, Range::at_least(1), "",
                         "alpha-expansion sweeps over all labels at most");
  t.flag("warm_start", &P::warm_start,
         "the expansion starts from the previous iteration's labels (alpha_expansion only)");
  t.flag("orthogonal_fit", &P::orthogonal_fit, "total least squares (false: y(x) least squares)");
  t.flag("weighted_fit", &P::weighted_fit, "weight clustered points by the returns they stand for");
  t.integer<std::size_t>("l1_refit_passes", &P::l1_refit_passes, Range::any(), "",
                         "reweighted passes towards the sum of distances (0: least squares)");
  // pcl-ransac's own parameters (findlines/pcl_ransac.hpp), prefixed: max_iterations is also
  // the six's.
  t.number(
      "ransac_distance_threshold", [](P& s) -> double& { return s.pcl_ransac.distance_threshold; },
      Range::above(0), "m", "pcl-ransac: a point within this of a line is one of its inliers");
  t.integer<std::size_t>(
      "ransac_max_iterations", [](P& s) -> std::size_t& { return s.pcl_ransac.max_iterations; },
      Range::closed(1, 1000000), "", "pcl-ransac: RANSAC hypotheses per line at most");
  t.integer<std::size_t>(
      "ransac_min_inliers", [](P& s) -> std::size_t& { return s.pcl_ransac.min_inliers; },
      Range::at_least(3), "points", "pcl-ransac: a line needs this many inliers");
  t.integer<std::size_t>(
      "ransac_max_lines", [](P& s) -> std::size_t& { return s.pcl_ransac.max_lines; },
      Range::at_least(1), "", "pcl-ransac: the search ends after this many lines");
  t.flag(
      "ransac_clustered", [](P& s) -> bool& { return s.pcl_ransac.clustered; },
      "pcl-ransac: fit the centre-of-mass clusters (cluster_epsilon) instead of the raw returns");
  t.validator([](const P& params) { params.validate(); }, "samples_per_model");
  t.validator([](const P& params) { params.pcl_ransac.validate(); }, "ransac_max_lines");
  return t;
}

// Which tuning keys each algorithm uses beyond the common ones (the Variant table of
// algorithms/findlines/src/line_extractor.cpp: energy-ratio selection and divide_factor for the
// Pearl family, population and fitness for the genetic ones, clustering for the one-point ones;
// rgoppni shares points between lines, so no labelling runs). A key no algorithm lists here is
// common to all of them and goes directly in `tuning`.
const std::map<std::string, std::vector<std::string>, std::less<>>& algorithm_keys() {
  static const std::vector<std::string> pearl{"stall_iterations",        "divide_factor",
                                              "worst_energy_size_ratio", "raw_labelling",
                                              "alpha_max_cycles",        "warm_start"};
  static const std::vector<std::string> genetic{"population_size", "keep_best", "keep_fraction",
                                                "fitness_energy_weight"};
  const auto join = [](std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  static const std::vector<std::string> clustered =
      join(genetic, {"cluster_epsilon", "weighted_fit"});
  static const std::map<std::string, std::vector<std::string>, std::less<>> keys{
      {"pearl", pearl},
      {"ruby", pearl},
      {"ruby-genetic", join(genetic, {"raw_labelling", "alpha_max_cycles", "warm_start"})},
      {"rgop", join(clustered, {"clustered_labelling", "alpha_max_cycles", "warm_start"})},
      {"rgoppn", join(clustered, {"clustered_labelling", "alpha_max_cycles", "warm_start"})},
      {"rgoppni", clustered},
      {"pcl-ransac",
       {"ransac_distance_threshold", "ransac_max_iterations", "ransac_min_inliers",
        "ransac_max_lines", "ransac_clustered", "cluster_epsilon"}},
  };
  return keys;
}

bool listed(const std::vector<std::string>& list, std::string_view key) {
  return std::find(list.begin(), list.end(), key) != list.end();
}

// Keys some algorithm uses and another does not: they go in that algorithm's block.
bool algorithm_specific(std::string_view key) {
  for (const auto& [name, keys] : algorithm_keys()) {
    if (listed(keys, key)) return true;
  }
  return false;
}

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
  return out;
}

std::vector<std::string> users_of(std::string_view key) {
  std::vector<std::string> out;
  for (const auto name : findlines::algorithm_names()) {
    const auto it = algorithm_keys().find(name);
    if (it != algorithm_keys().end() && listed(it->second, key)) out.emplace_back(name);
  }
  return out;
}

// `tuning`: the keys every algorithm uses, and one block per algorithm (`tuning: {rgop: {...}}`)
// with the keys only some use. A block's keys must be ones its algorithm uses; the chosen
// algorithm's block is applied, the others' are checked and kept for a graph that switches
// algorithm (engrais-sim --algorithm).
findlines::Params read_tuning(const Parameters& tuning, const std::string& algorithm) {
  static const ParameterTable<findlines::Params> table = tuning_table();
  std::vector<std::string> names;
  for (const auto n : findlines::algorithm_names()) names.emplace_back(n);
  for (const auto& key : tuning.keys()) {
    if (algorithm_specific(key) && !listed(names, key)) {
      const auto users = users_of(key);
      tuning.fail(key, "not every algorithm uses it: give it in the block of the algorithm (" +
                           joined(users) + "), e.g. tuning: {" +
                           (users.empty() ? algorithm : users.front()) + ": {" + key + ": ...}}");
    }
  }
  findlines::Params chosen;
  table.read_entries(tuning, chosen, [](std::string_view key) { return !algorithm_specific(key); });
  const auto check_block = [&](const Parameters& block, const std::string& name,
                               findlines::Params& params) {
    const auto it = algorithm_keys().find(name);
    const std::vector<std::string> none;
    const auto& own = it == algorithm_keys().end() ? none : it->second;
    for (const auto& key : block.keys()) {
      if (!listed(own, key) && (algorithm_specific(key) || listed(table.keys(), key))) {
        block.fail(key, "algorithm '" + name + "' does not use it" +
                            (own.empty() ? std::string(" (it takes no block)")
                                         : " (its block takes: " + joined(own) + ")") +
                            (algorithm_specific(key) ? "" : "; common keys go directly in tuning"));
      }
    }
    table.read_entries(block, params, [&](std::string_view key) { return listed(own, key); });
  };
  // One Parameters per block: a second child of the same key would count none of its keys used.
  std::optional<Parameters> own;
  for (const auto& name : names) {
    if (!tuning.has(name)) continue;
    const Parameters block = tuning.child(name);
    if (name == algorithm) {
      check_block(block, name, chosen);
      own = block;
    } else {
      findlines::Params other = chosen;
      check_block(block, name, other);
      table.check(block, other);
    }
  }
  try {
    chosen.validate();
    chosen.pcl_ransac.validate();
  } catch (const std::invalid_argument& e) {
    // pcl-ransac's messages name its fields without the table's prefix.
    const std::string what = e.what();
    const std::string ransac = "pcl-ransac params: ";
    std::string key =
        what.rfind(ransac, 0) == 0
            ? "ransac_" + what.substr(ransac.size(), what.find(' ', ransac.size()) - ransac.size())
            : composition::key_named_in(e.what(), table.keys());
    if (key.empty()) key = "samples_per_model";  // every message of validate() names its field
    if (algorithm_specific(key) && own) own->fail(key, e.what());
    tuning.fail(key, e.what());
  }
  return chosen;
}

struct RepeatSettings {
  bool enabled = false;
  findlines::RepeatOptions options;
};

ParameterTable<RepeatSettings> repeat_table() {
  ParameterTable<RepeatSettings> t;
  t.flag("enabled", &RepeatSettings::enabled,
         "rerun on the same scan within a share of the scan period (the robot's mode)");
  t.number(
      "budget_fraction", [](RepeatSettings& s) -> double& { return s.options.budget_fraction; },
      Range::open_closed(0, 1), "", "share of the scan period the reruns may use");
  t.custom(
      "scan_period",
      [](const Parameters& p, RepeatSettings& s) {
        s.options.period_ns =
            composition::from_seconds(p.get_seconds("scan_period", 0.025)).count();
      },
      {"scan_period", "seconds", "", "> 0", "s", "the lidar's scan period"},
      [](const RepeatSettings& s) {
        return composition::format_number(static_cast<double>(s.options.period_ns) * 1e-9);
      });
  t.integer<std::size_t>(
      "max_runs", [](RepeatSettings& s) -> std::size_t& { return s.options.max_runs; },
      Range::at_least(1), "", "reruns of one scan at most (a bound should the clock not advance)");
  // period_ns is the graph's scan_period.
  t.validator([](const RepeatSettings& s) { s.options.validate(); }, "scan_period");
  return t;
}

// The tuning and repeat values a block resolves to, for its algorithm.
std::vector<ParameterDoc> effective_findlines(const Parameters& p) {
  const auto algorithm = p.get<std::string>("algorithm", "rgop");
  std::vector<ParameterDoc> rows;
  for (auto row : tuning_table().describe(read_tuning(p.child("tuning"), algorithm))) {
    row.key = "tuning." + row.key;
    rows.push_back(row);
  }
  for (auto row : repeat_table().describe(repeat_table().read(p.child("repeat")))) {
    row.key = "repeat." + row.key;
    rows.push_back(row);
  }
  return rows;
}

composition::ParameterSchema describe_findlines() {
  composition::ParameterSchema schema;
  std::vector<std::string> names;
  for (const auto n : findlines::algorithm_names()) names.emplace_back(n);
  schema.rows.push_back(
      {"algorithm", "one of: " + joined(names), "rgop", "", "", "the line extractor"});
  schema.rows.push_back({"seed", "count", "the graph's seed", "", "", "seed of its random draws"});
  schema.rows.push_back(
      {"tuning", "block", "", "", "", "keys every algorithm uses; the others in tuning.ALGORITHM"});
  const findlines::Params defaults;
  auto tuning = tuning_table().describe(defaults);
  std::stable_partition(tuning.begin(), tuning.end(),
                        [](const ParameterDoc& row) { return !algorithm_specific(row.key); });
  for (auto row : tuning) {
    const auto users = users_of(row.key);
    if (algorithm_specific(row.key)) {
      row.doc += " (used by " + joined(users) + ")";
      row.key = "tuning.ALGORITHM." + row.key;
    } else {
      row.key = "tuning." + row.key;
    }
    schema.rows.push_back(row);
  }
  schema.rows.push_back({"repeat", "block", "", "", "", "rerunning on the same scan"});
  for (auto row : repeat_table().describe()) {
    row.key = "repeat." + row.key;
    schema.rows.push_back(row);
  }
  schema.notes.push_back(
      "a key in tuning.ALGORITHM that the algorithm does not use is an error; the chosen "
      "algorithm's block applies, the other algorithms' blocks are checked and kept");
  return schema;
}

}  // namespace

class FindlinesComponent final : public composition::Component {
 public:
  explicit FindlinesComponent(Context& context)
      : context_(context), publisher_(context.publisher<engrais_msgs::msg::LineSet>("lines")) {
    const Parameters& p = context.parameters();
    algorithm_ = p.get<std::string>("algorithm", "rgop");
    const auto names = findlines::algorithm_names();
    if (std::find(names.begin(), names.end(), algorithm_) == names.end()) {
      try {
        (void)findlines::make_line_extractor(algorithm_);
      } catch (const std::invalid_argument& e) {
        p.fail("algorithm", e.what());
      }
    }
    const auto seed = p.get<std::uint64_t>("seed", context.seed());
    extractor_ = findlines::make_line_extractor(algorithm_,
                                                read_tuning(p.child("tuning"), algorithm_), seed);
    // The real robot's mode: rerun on the same scan within a share of the scan period, so that a
    // randomised algorithm uses the time the next scan leaves it.
    static const ParameterTable<RepeatSettings> repeat_settings = repeat_table();
    const RepeatSettings repeat = repeat_settings.read(p.child("repeat"));
    repeat_ = repeat.enabled;
    repeat_options_ = repeat.options;
    context.subscribe<engrais_msgs::msg::PointSet>(
        "points",
        [this](const std::shared_ptr<const engrais_msgs::msg::PointSet>& m) { on_points(*m); });
    // Time against the budget: the repeat budget when repeating, else one scan period.
    const double budget = static_cast<double>(repeat_options_.period_ns) * 1e-9 *
                          (repeat_ ? repeat_options_.budget_fraction : 1.0);
    report_diagnostics(context, [this, budget] {
      Diagnostic d;
      d.name = context_.name() + ": findlines time";
      char text[160];
      if (calls_ == 0) {
        d.level = diagnostic_level::STALE;
        d.message = "no points to work on";
      } else {
        const double mean = time_sum_ / static_cast<double>(calls_);
        d.level = time_max_ > budget ? diagnostic_level::WARN : diagnostic_level::OK;
        std::snprintf(text, sizeof text, "%s: mean %.1f ms, max %.1f ms, budget %.1f ms",
                      algorithm_.c_str(), 1e3 * mean, 1e3 * time_max_, 1e3 * budget);
        d.message = text;
        d.add("mean_s", std::to_string(mean)).add("max_s", std::to_string(time_max_));
      }
      d.add("budget_s", std::to_string(budget)).add("calls", std::to_string(calls_));
      calls_ = 0;
      time_sum_ = time_max_ = 0.0;
      return std::vector<Diagnostic>{d};
    });
  }

 private:
  // Wall-clock nanoseconds of the algorithm's own timing, from the findlines library.
  const findlines::NanosecondClock steady_ns_ = findlines::steady_nanosecond_clock();

  void on_points(const engrais_msgs::msg::PointSet& message) {
    points_ = to_points(message);
    if (!repeat_) {
      // Wall-clock time of the algorithm alone, as the paper measures it; it is reported, never
      // fed back, so the run stays reproducible on the virtual clock.
      const auto t0 = steady_ns_();
      const findlines::Result result = extractor_->extract(points_);
      publish(message.header(), result, static_cast<double>(steady_ns_() - t0) * 1e-9);
      return;
    }
    std::int64_t last = steady_ns_();
    for (const auto& result :
         findlines::extract_within_budget(*extractor_, points_, repeat_options_, steady_ns_)) {
      const std::int64_t now = steady_ns_();
      publish(message.header(), result, static_cast<double>(now - last) * 1e-9);
      last = now;
    }
  }

  void publish(const std_msgs::msg::Header& header, const findlines::Result& result,
               double seconds) {
    auto out = std::make_shared<engrais_msgs::msg::LineSet>();
    out->header(header);
    out->algorithm(algorithm_);
    out->compute_time(seconds);
    ++calls_;
    time_sum_ += seconds;
    time_max_ = std::max(time_max_, seconds);
    out->input_points(static_cast<std::uint32_t>(result.input_points));
    out->lines().reserve(result.lines.size());
    for (const auto& line : result.lines) out->lines().push_back(to_message(line));
    publisher_.publish(std::move(out));
  }

  Context& context_;
  composition::Publisher<engrais_msgs::msg::LineSet> publisher_;
  std::string algorithm_;
  std::unique_ptr<findlines::LineExtractor> extractor_;
  bool repeat_ = false;
  findlines::RepeatOptions repeat_options_;
  geometry::PointSet points_;
  std::size_t calls_ = 0;  // since the last diagnostics
  double time_sum_ = 0.0, time_max_ = 0.0;
};

}  // namespace engrais::components

ENGRAIS_REGISTER_COMPONENT(
    engrais::components::FindlinesComponent, engrais::components::type_names::kFindlines,
    "points -> crop rows with one of six algorithms (algorithm, seed, tuning, repeat)")
ENGRAIS_REGISTER_PARAMETERS(engrais::components::type_names::kFindlines,
                            engrais::components::describe_findlines,
                            engrais::components::effective_findlines)
