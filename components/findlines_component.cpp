// engrais::Findlines: points of one lidar in, crop rows (y = a x + b, lidar frame) out. Usable on
// either lidar; the algorithm and its tuning come from the graph file.
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "engrais/components/conversions.hpp"
#include "engrais/components/diagnostics.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/findlines/line_extractor.hpp"
#include "engrais/findlines/repeat.hpp"

namespace engrais::components {

using composition::Context;
using composition::Parameters;

namespace {

findlines::Labelling read_labelling(const Parameters& p, const std::string& key,
                                    findlines::Labelling fallback) {
  const auto text = p.get<std::string>(
      key, fallback == findlines::Labelling::kGreedy ? "greedy" : "alpha_expansion");
  if (text == "greedy") return findlines::Labelling::kGreedy;
  if (text == "alpha_expansion") return findlines::Labelling::kAlphaExpansion;
  p.fail(key, "must be 'greedy' or 'alpha_expansion', got '" + text + "'");
}

std::size_t read_count(const Parameters& p, const std::string& key, std::size_t fallback) {
  return static_cast<std::size_t>(p.get<std::uint64_t>(key, fallback));
}

findlines::Params read_params(const Parameters& p) {
  findlines::Params f;
  f.samples_per_model = read_count(p, "samples_per_model", f.samples_per_model);
  f.max_iterations = read_count(p, "max_iterations", f.max_iterations);
  f.stall_iterations = read_count(p, "stall_iterations", f.stall_iterations);
  f.divide_factor = read_count(p, "divide_factor", f.divide_factor);
  f.outlier_penalty = p.get<double>("outlier_penalty", f.outlier_penalty);
  f.outlier_distance = p.get<double>("outlier_distance", f.outlier_distance);
  f.zeta = p.get<double>("zeta", f.zeta);
  f.lambda = p.get<double>("lambda", f.lambda);
  f.same_slope_threshold = p.get<double>("same_slope_threshold", f.same_slope_threshold);
  f.same_intercept_threshold =
      p.get<double>("same_intercept_threshold", f.same_intercept_threshold);
  f.worst_energy_size_ratio = p.get<double>("worst_energy_size_ratio", f.worst_energy_size_ratio);
  f.min_model_points = read_count(p, "min_model_points", f.min_model_points);
  f.population_size = read_count(p, "population_size", f.population_size);
  f.keep_best = read_count(p, "keep_best", f.keep_best);
  f.keep_fraction = p.get<double>("keep_fraction", f.keep_fraction);
  f.fitness_energy_weight = p.get<double>("fitness_energy_weight", f.fitness_energy_weight);
  f.cluster_epsilon = p.get<double>("cluster_epsilon", f.cluster_epsilon);
  f.neighbourhood_k = read_count(p, "neighbourhood_k", f.neighbourhood_k);
  f.raw_labelling = read_labelling(p, "raw_labelling", f.raw_labelling);
  f.clustered_labelling = read_labelling(p, "clustered_labelling", f.clustered_labelling);
  f.stem_radius = p.get<double>("stem_radius", f.stem_radius);
  f.alpha_max_cycles = read_count(p, "alpha_max_cycles", f.alpha_max_cycles);
  f.warm_start = p.get<bool>("warm_start", f.warm_start);
  f.orthogonal_fit = p.get<bool>("orthogonal_fit", f.orthogonal_fit);
  f.weighted_fit = p.get<bool>("weighted_fit", f.weighted_fit);
  // pcl-ransac's own block (findlines/pcl_ransac.hpp).
  const Parameters r = p.child("pcl_ransac");
  auto& ransac = f.pcl_ransac;
  ransac.distance_threshold = r.get<double>("distance_threshold", ransac.distance_threshold);
  ransac.max_iterations = read_count(r, "max_iterations", ransac.max_iterations);
  ransac.min_inliers = read_count(r, "min_inliers", ransac.min_inliers);
  ransac.max_lines = read_count(r, "max_lines", ransac.max_lines);
  ransac.clustered = r.get<bool>("clustered", ransac.clustered);
  try {
    f.validate();
    ransac.validate();
  } catch (const std::invalid_argument& e) {
    p.fail("tuning", e.what());
  }
  return f;
}

}  // namespace

class FindlinesComponent final : public composition::Component {
 public:
  explicit FindlinesComponent(Context& context)
      : context_(context), publisher_(context.publisher<engrais_msgs::msg::LineSet>("lines")) {
    const Parameters& p = context.parameters();
    algorithm_ = p.get<std::string>("algorithm", "rgop");
    const auto seed = p.get<std::uint64_t>("seed", context.seed());
    try {
      extractor_ = findlines::make_line_extractor(algorithm_, read_params(p.child("tuning")), seed);
    } catch (const std::invalid_argument& e) {
      p.fail("algorithm", e.what());
    }
    // The real robot's mode: rerun on the same scan within a share of the scan period, so that a
    // randomised algorithm uses the time the next scan leaves it.
    const Parameters repeat = p.child("repeat");
    repeat_ = repeat.get<bool>("enabled", false);
    repeat_options_.budget_fraction =
        repeat.get<double>("budget_fraction", repeat_options_.budget_fraction);
    repeat_options_.period_ns =
        composition::from_seconds(repeat.get<double>("scan_period", 0.025)).count();
    try {
      repeat_options_.validate();
    } catch (const std::invalid_argument& e) {
      repeat.fail("budget_fraction", e.what());
    }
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
        d.level = msgs::kDiagnosticStale;
        d.message = "no points to work on";
      } else {
        const double mean = time_sum_ / static_cast<double>(calls_);
        d.level = time_max_ > budget ? msgs::kDiagnosticWarn : msgs::kDiagnosticOk;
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
    engrais::components::FindlinesComponent, "engrais::Findlines",
    "points -> crop rows with one of six algorithms (algorithm, seed, tuning, repeat)")
