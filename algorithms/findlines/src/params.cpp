#include <cmath>
#include <stdexcept>
#include <string>

#include "engrais/findlines/neighbourhood.hpp"
#include "engrais/findlines/params.hpp"

namespace engrais::findlines {
namespace {

void require(bool ok, const char* field, const char* rule) {
  if (!ok) throw std::invalid_argument(std::string("findlines params: ") + field + " " + rule);
}

bool positive(double v) {
  return std::isfinite(v) && v > 0.0;
}
bool non_negative(double v) {
  return std::isfinite(v) && v >= 0.0;
}

}  // namespace

void Params::validate() const {
  require(samples_per_model >= 2, "samples_per_model", "must be >= 2");
  require(max_iterations >= 1, "max_iterations", "must be >= 1");
  require(divide_factor >= 1, "divide_factor", "must be >= 1");
  require(non_negative(outlier_penalty), "outlier_penalty", "must be finite and >= 0");
  require(positive(outlier_distance), "outlier_distance", "must be finite and > 0");
  require(positive(zeta), "zeta", "must be finite and > 0");
  require(non_negative(lambda), "lambda", "must be finite and >= 0");
  require(non_negative(same_slope_threshold), "same_slope_threshold", "must be finite and >= 0");
  require(non_negative(same_intercept_threshold), "same_intercept_threshold",
          "must be finite and >= 0");
  require(positive(worst_energy_size_ratio), "worst_energy_size_ratio", "must be finite and > 0");
  require(min_model_points >= 2, "min_model_points", "must be >= 2");
  require(population_size >= 1 && population_size <= 64, "population_size", "must be in [1, 64]");
  require(keep_best >= 1, "keep_best", "must be >= 1");
  require(std::isfinite(keep_fraction) && keep_fraction >= 0.0 && keep_fraction <= 1.0,
          "keep_fraction", "must be in [0, 1]");
  require(non_negative(fitness_energy_weight), "fitness_energy_weight", "must be finite and >= 0");
  require(non_negative(stem_radius), "stem_radius", "must be finite and >= 0");
  require(non_negative(cluster_epsilon), "cluster_epsilon", "must be finite and >= 0");
  require(neighbourhood_k >= 1, "neighbourhood_k", "must be >= 1");
  require(neighbourhood_k <= kMaxNeighbourhoodK, "neighbourhood_k", "must be <= 16");
  require(alpha_max_cycles >= 1, "alpha_max_cycles", "must be >= 1");
}

void PclRansacParams::validate() const {
  const auto check = [](bool ok, const char* field, const char* rule) {
    if (!ok) throw std::invalid_argument(std::string("pcl-ransac params: ") + field + " " + rule);
  };
  check(positive(distance_threshold), "distance_threshold", "must be finite and > 0");
  check(max_iterations >= 1, "max_iterations", "must be >= 1");
  // PCL counts its iterations in an int.
  check(max_iterations <= 1000000, "max_iterations", "must be <= 1000000");
  // PCL refits a line from three inliers on (with two it warns and keeps the sampled line).
  check(min_inliers >= 3, "min_inliers", "must be >= 3");
  check(max_lines >= 1, "max_lines", "must be >= 1");
}

}  // namespace engrais::findlines
