// The parametric field family of the stress suite: fields unlike the four paper fields, each one
// drawn from a seed (`generated:family:SEED`), with the parameters drawn reported beside it.
//
// What one field of the family can be (every range uniform unless said otherwise):
//   row spacing D 0.9-1.6 m; 4-12 rows; nominal row length 10-60 m;
//   in-row spacing 0.1-0.9 m (crops at that pitch along the row);
//   jitter J 0-0.07 m: each crop moves up to J across the row and up to min(J, pitch / 4) along;
//   bow: straight with probability 1/3, else a circular bend of radius 100-1000 m (log-uniform,
//     either side), the rows staying parallel (concentric arcs), as a seeder following a bent
//     guidance line plants them;
//   ragged ends: each row starts up to R m late and ends up to R m early, R 0-2 m per field;
//   holes: 0 to 1 + length / 10 of them, each 0.5-3 m long, in the left, the right or both rows
//     of a random lane;
//   weeds: 0-400, anywhere from half a lane outside the first row to half a lane outside the last
//     and from 1 m before the rows to 1 m after (they follow the bow), on the row lines included,
//     but never closer than 5 cm (centre to centre: the stems do not overlap) to a crop or another
//     weed.
// Lane 0 (between rows 0 and 1) starts at x = 0 on y = 0 heading along +x, so a robot at
// (0, 0, 0) stands at the first plants of the first lane, as on the paper fields.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "engrais/sim/field.hpp"

namespace engrais::sim {

struct FamilyHole {
  int lane = 0;
  enum class Side { right, left, both } side = Side::both;  // rows lane and lane + 1
  double from = 0.0;                                        // m along the field
  double length = 0.0;
};

struct FamilyParams {
  double row_spacing = 1.2;
  double plant_spacing = 0.3;
  double jitter = 0.03;
  int row_count = 6;
  double row_length = 20.0;
  double radius = 0.0;  // signed radius of curvature, m (bends towards +y when > 0); 0: straight
  double ragged = 0.0;  // rows start up to this late and end up to this early
  std::vector<double> row_start;  // per row, m along the field (lane 0 starts at 0)
  std::vector<double> row_end;
  std::vector<FamilyHole> holes;
  int weed_count = 0;
  double stem_radius = 0.02;
};

// Draws the parameters above. Deterministic for a given rng state.
FamilyParams draw_family_params(std::mt19937_64& rng);

// Plants, row ids and the exact row and lane lines of `params`; `rng` places crops and weeds.
// Throws std::invalid_argument naming the parameter when `params` is outside what the geometry
// can describe (rows turning past 90 degrees, fewer than two rows, ...).
Field build_family_field(const FamilyParams& params, std::mt19937_64& rng, const std::string& name);

// One field of the family: draw_family_params then build_family_field from
// std::mt19937_64(seed), named family-genSEED, with the drawn parameters in Field::drawn.
Field family_field(std::uint64_t seed);

}  // namespace engrais::sim
