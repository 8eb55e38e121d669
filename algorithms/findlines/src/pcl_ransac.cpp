// "pcl-ransac": sequential RANSAC on PCL's line model (docs/design/findlines.md, section 7).
#include "pcl_ransac_extractor.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_line.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "engrais/findlines/clustering.hpp"

namespace engrais::findlines::detail {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// A direction closer to the y axis than this has no y = a x + b form (the engine's limit too).
constexpr double kMaxSlope = 1e6;

// pcl::SACSegmentation builds a new model for every segment() call, and every model seeds its
// random generator with 12345 (or the wall clock when asked to be random): the same draws for
// every line of every scan, whatever the graph's seed. The generator is a protected member of
// the model, so this model lets the extractor seed it; RandomSampleConsensus draws only from the
// model's generator (its own, seeded likewise, serves other estimators), so a call is
// reproducible from the extractor's seed and shares no state with another extractor or thread.
class SeededLineModel final : public pcl::SampleConsensusModelLine<pcl::PointXYZ> {
 public:
  explicit SeededLineModel(const Cloud::ConstPtr& cloud)
      : pcl::SampleConsensusModelLine<pcl::PointXYZ>(cloud) {}
  void seed(std::uint32_t value) { rng_alg_.seed(value); }
};

class PclRansacExtractor final : public LineExtractor {
 public:
  PclRansacExtractor(const Params& params, std::uint64_t seed) : params_(params), rng_(seed) {
    params_.validate();
    params_.pcl_ransac.validate();
  }

  std::string_view name() const override { return "pcl-ransac"; }
  void reset() override {}

  Result extract(std::span<const geometry::Point2> raw) override {
    const PclRansacParams& opt = params_.pcl_ransac;
    prepare(raw);
    Result result;
    result.input_points = points_.size();
    // One draw per call whatever the scan holds, so that a call's draws do not depend on the
    // calls before it other than through their number.
    const auto call_seed = static_cast<std::uint32_t>(rng_() >> 32);
    const std::size_t enough = opt.min_inliers;
    if (points_.size() < enough) {
      result.energy = static_cast<double>(points_.size()) * params_.outlier_penalty;
      return result;
    }
    auto cloud = std::make_shared<Cloud>();
    cloud->reserve(points_.size());
    for (const auto& p : points_) {
      cloud->push_back({static_cast<float>(p.x), static_cast<float>(p.y), 0.0F});
    }
    auto model = std::make_shared<SeededLineModel>(cloud);
    model->seed(call_seed);
    pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, opt.distance_threshold);
    ransac.setMaxIterations(static_cast<int>(opt.max_iterations));

    pcl::Indices remaining(points_.size());
    for (std::size_t i = 0; i < remaining.size(); ++i) remaining[i] = static_cast<int>(i);
    std::vector<char> taken(points_.size(), 0);
    pcl::Indices inliers;
    Eigen::VectorXf coefficients, refined;
    while (remaining.size() >= enough && result.lines.size() < opt.max_lines) {
      model->setIndices(remaining);
      if (!ransac.computeModel()) break;
      ransac.getInliers(inliers);
      if (inliers.size() < enough) break;
      ransac.getModelCoefficients(coefficients);
      // As SACSegmentation's optimised coefficients: the inliers' principal axis, then the
      // inliers of that line.
      model->optimizeModelCoefficients(inliers, coefficients, refined);
      model->selectWithinDistance(refined, opt.distance_threshold, inliers);
      if (inliers.size() < enough) break;
      for (const int i : inliers) taken[static_cast<std::size_t>(i)] = 1;
      add_line(refined, inliers, result);
      std::erase_if(remaining, [&](int i) { return taken[static_cast<std::size_t>(i)] != 0; });
    }
    std::size_t explained = 0;
    for (const auto& l : result.lines) {
      explained += l.support;
      result.energy += l.energy;
    }
    result.energy += static_cast<double>(points_.size() - explained) * params_.outlier_penalty;
    std::stable_sort(result.lines.begin(), result.lines.end(),
                     [](const geometry::Line& x, const geometry::Line& y) {
                       return std::abs(x.perpendicular_offset()) <
                              std::abs(y.perpendicular_offset());
                     });
    return result;
  }

 private:
  // The six's input: finite points only, pushed to the stem centre, clustered if asked.
  void prepare(std::span<const geometry::Point2> raw) {
    push_to_stem_centres(raw, params_.stem_radius, corrected_);
    points_.clear();
    if (params_.pcl_ransac.clustered) {
      cluster_center_of_mass(corrected_, params_.cluster_epsilon, points_);
    } else {
      points_ = corrected_;
    }
  }

  // A line through the refined model's point along its direction; a line along the y axis has no
  // slope form and is dropped (its points are taken all the same, as outliers are).
  void add_line(const Eigen::VectorXf& c, const pcl::Indices& inliers, Result& result) const {
    const Eigen::Vector2d point(c[0], c[1]);
    const Eigen::Vector2d direction = Eigen::Vector2d(c[3], c[4]).normalized();
    if (!(std::abs(direction.x()) * kMaxSlope > std::abs(direction.y()))) return;
    geometry::Line line;
    line.slope = direction.y() / direction.x();
    line.intercept = point.y() - line.slope * point.x();
    line.x_min = std::numeric_limits<double>::infinity();
    line.x_max = -line.x_min;
    for (const int i : inliers) {
      const geometry::Point2& p = points_[static_cast<std::size_t>(i)];
      line.x_min = std::min(line.x_min, p.x);
      line.x_max = std::max(line.x_max, p.x);
      line.energy += line.distance_to(p);
    }
    line.support = inliers.size();
    if (std::isfinite(line.slope) && std::isfinite(line.intercept)) result.lines.push_back(line);
  }

  Params params_;
  std::mt19937_64 rng_;
  geometry::PointSet corrected_, points_;
};

}  // namespace

std::unique_ptr<LineExtractor> make_pcl_ransac(const Params& params, std::uint64_t seed) {
  return std::make_unique<PclRansacExtractor>(params, seed);
}

}  // namespace engrais::findlines::detail
