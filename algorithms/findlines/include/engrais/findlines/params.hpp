// Tuning of the findlines algorithms (the method: docs/design/findlines.md). Defaults are the
// original ENGRAIS code's constants except where that code contradicts the method as the design
// document states it; each such case is noted.
#pragma once

#include <cstddef>

#include "engrais/findlines/pcl_ransac.hpp"

namespace engrais::findlines {

enum class Labelling {
  kGreedy,          // each point to its nearest line within outlier_distance (the original)
  kAlphaExpansion,  // minimises the energy, equation (1), with alpha-expansion moves
};

struct Params {
  // --- common to all six ---
  std::size_t samples_per_model = 3;  // points drawn to seed one candidate line
  std::size_t max_iterations = 10;
  // pearl/ruby: when > 0, the call ends after this many consecutive iterations that do not
  // lower the energy (Pearl's step 3 ends at the first; the genetic variants always run
  // max_iterations). Off by default: 1 and 2 miss a near row on some clean
  // test scans, and with 3 (and warm_start) Pearl failed 3 of its first 60 closed-loop runs
  // (engrais2 seeds 9 and 14, engrais4 seed 16) that succeed with both off, although
  // bench_findlines' per-scan accuracy is the same; it saves ~20 % of Pearl's time.
  std::size_t stall_iterations = 0;
  std::size_t divide_factor = 6;  // pearl/ruby: floor(outliers / 6) new candidates
  double outlier_penalty = 3.0;   // energy of one point labelled L_empty
  double outlier_distance = 0.2;  // m; a point may join a line only closer than this
  // m; kernel width of w_pq. At 3 m, twice the row spacing, every pair of N costs about
  // lambda = 4, more than an outlier (3), so splitting the points into rows raises the energy
  // and configurations that leave whole rows as outliers win. 0.3 m, the
  // stem spacing, penalises splitting one stem or neighbouring stems, not separating rows.
  double zeta = 0.3;
  double lambda = 4.0;  // weight of the pair penalty
  double same_slope_threshold = 0.1;
  double same_intercept_threshold = 0.2;  // m
  double worst_energy_size_ratio = 0.7;   // pearl/ruby: erase when energy/(n*p) >= this
  std::size_t min_model_points = 4;       // models with fewer points die (original: "<= 3")

  // --- the genetic variants ---
  std::size_t population_size = 40;     // candidates after each (re)population
  std::size_t keep_best = 6;            // the method's "6 best"
  double keep_fraction = 0.25;          // keep max(floor(keep_fraction * count), keep_best)
  double fitness_energy_weight = 10.0;  // equation (4): (b^2 + 10 E) / (p n^2)

  // --- sensor model ---
  // A lidar sees the near surface of a stem, biasing every row towards the sensor by about a
  // stem radius. Each return is pushed away from the sensor along its ray by pi/4 * stem_radius,
  // the mean depth of a hit point behind the stem's front (uniform beam offsets across it). The
  // plants of the paper fields have r = 0.02; 0 disables the correction, as in
  // the original code. Needs the points in the sensor frame.
  double stem_radius = 0.02;

  // --- centre-of-mass clustering (one-point variants) ---
  double cluster_epsilon = 0.10;  // m, between consecutive points: one stem's returns

  // --- the neighbourhood N of equation (1) (see neighbourhood.hpp) ---
  std::size_t neighbourhood_k = 4;           // symmetric k nearest neighbours (Euclidean)
  std::size_t neighbourhood_scan_order = 1;  // plus the next points in scan order

  // --- labelling ---
  // On raw points (pearl, ruby, ruby-genetic) one stem gives up to ~15 returns and a line
  // through them alone looks good to the data term; the smoothness term of the expansion keeps
  // them with their row. One centroid per object (rgop, rgoppn) makes the greedy labelling
  // enough, and much cheaper. rgoppni lets a point join every line within outlier_distance.
  Labelling raw_labelling = Labelling::kAlphaExpansion;
  Labelling clustered_labelling = Labelling::kGreedy;
  std::size_t alpha_max_cycles = 4;  // sweeps over all labels; stops earlier when none changes
  // After a call's first iteration the expansion starts from the labels the previous iteration
  // left (Pearl's own idea: start from the last iteration's result) instead of
  // from the greedy labelling: the same per-scan accuracy on bench_findlines' scans for ~25 %
  // less time, but off by default (see stall_iterations: the closed-loop failures were with
  // both on).
  bool warm_start = false;

  // --- line fits ---
  bool orthogonal_fit = true;  // total least squares (equation (3) is perpendicular); else OLS
  bool weighted_fit = false;   // weight clustered points by the returns they stand for
  // Equation (3) minimises the sum of distances (L1), not of their squares: after the least
  // squares refit this many reweighted passes approach it (0: plain least squares, as the
  // original).
  std::size_t l1_refit_passes = 2;

  // --- pcl-ransac (its own; it shares stem_radius, cluster_epsilon and outlier_penalty) ---
  PclRansacParams pcl_ransac;

  // Throws std::invalid_argument naming the first bad field (pcl_ransac's are checked by
  // PclRansacParams::validate, when pcl-ransac is made).
  void validate() const;
};

}  // namespace engrais::findlines
