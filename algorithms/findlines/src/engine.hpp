// The loop shared by the six energy methods (docs/design/findlines.md, sections 3-6),
// configured by a Variant. Internal.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <span>
#include <string_view>
#include <vector>

#include "engrais/findlines/alpha_expansion.hpp"
#include "engrais/findlines/line_extractor.hpp"
#include "engrais/findlines/line_fit.hpp"
#include "engrais/findlines/neighbourhood.hpp"
#include "engrais/findlines/params.hpp"

namespace engrais::findlines::detail {

enum class Selection {
  kEnergyRatio,          // pearl: erase when energy / n >= worst_energy_size_ratio
  kEnergyRatioParallel,  // ruby: the same with energy / (n * parallel count)
  kFitness,              // genetic: keep the max(floor(keep_fraction * count), keep_best) fittest
};

struct Variant {
  std::string_view name;
  bool cluster = false;        // centre-of-mass input (one-point variants)
  bool persistent = false;     // lines survive from one call to the next (the Ruby family)
  bool genetic_fill = false;   // refill to population_size; else floor(outliers / divide_factor)
  bool split_sides = false;    // positive / negative sampling (rgoppn, rgoppni)
  bool shared_points = false;  // points are never consumed (rgoppni)
  Selection selection = Selection::kFitness;
  // Pearl ends at the first iteration that does not lower the energy, and Ruby behaves as Pearl
  // (docs/design/findlines.md, sections 3 and 4); the genetic variants (section 5) restore the
  // best configuration and go on to max_iterations.
  bool stop_when_no_decrease = false;
};

struct Model {
  double a = 0.0, b = 0.0;              // y = a x + b
  double nx = 0.0, ny = -1.0, c = 0.0;  // unit normal form nx x + ny y + c = 0
  double energy = 0.0;                  // sum of the members' perpendicular distances
  std::size_t support = 0;
  double x_min = 0.0, x_max = 0.0;
  int parallel = 1;
  double fitness = 0.0;
  int side = 0;  // rgoppn/rgoppni: +1 seeded left of the robot, -1 right, 0 unrestricted

  void set_line(double slope, double intercept);
  double distance(const geometry::Point2& p) const { return std::abs(nx * p.x + ny * p.y + c); }
};

class Engine {
 public:
  Engine(const Variant& variant, const Params& params, std::uint64_t seed);

  Result run(std::span<const geometry::Point2> raw);
  void reset();

 private:
  void prepare(std::span<const geometry::Point2> raw);
  void build_pools();
  void populate();
  void sample_from(const std::vector<std::uint32_t>& pool, std::size_t count, int side);
  void fuse();
  void assign();
  void update_stats();
  void refit(const std::vector<char>* only);
  void select();
  double energy() const;
  // Drops the models whose flag is 0 and renumbers the labels (their points become outliers).
  void compact(const std::vector<char>& keep);
  void count_parallels();
  double side_slope() const;
  Result make_result(double energy) const;

  Variant variant_;
  Params params_;
  FitOptions fit_;
  Labelling labelling_;
  std::mt19937_64 rng_;

  std::vector<Model> carried_;  // lines remembered from the previous call
  double carried_slope_ = 0.0;
  bool has_carried_slope_ = false;

  geometry::PointSet corrected_;  // finite input points, stem-radius corrected
  geometry::PointSet points_;     // what the algorithm works on (clustered or not)
  // points_ as columns: the distance loops over all points of one line then vectorise.
  std::vector<double> px_, py_;
  Neighbourhood neighbourhood_;
  std::vector<Model> models_;
  std::vector<std::int32_t> label_;  // single-label variants; kOutlierLabel = -1
  std::vector<std::uint64_t> mask_;  // rgoppni: the set of lines each point belongs to

  std::vector<Model> best_models_;
  std::vector<std::int32_t> best_label_;
  std::vector<std::uint64_t> best_mask_;

  // scratch
  std::vector<std::uint32_t> pool_, pos_pool_, neg_pool_;
  std::vector<int> point_side_;  // +1 / -1 for the split variants, 0 otherwise
  std::vector<std::int32_t> remap_, into_;
  std::vector<double> nearest_;            // assign: distance to the best line so far, per point
  std::vector<double> slope_, intercept_;  // fuse: the models' lines as columns
  std::vector<int> side_;
  std::vector<char> absorbed_;
  std::vector<char> flags_;
  std::vector<LineAccumulator> acc_;
  std::vector<LineCoefficients> lines_;
  std::vector<std::uint32_t> order_;
  AlphaExpansion alpha_;
  bool warm_ = false;  // this iteration's expansion starts from the labels it inherits
};

}  // namespace engrais::findlines::detail
