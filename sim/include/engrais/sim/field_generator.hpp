// Random fields built with the generation rules of the four paper fields (sim/README.md).
#pragma once

#include <random>
#include <string>
#include <vector>

#include "engrais/sim/field.hpp"

namespace engrais::sim {

struct XSpan {
  double x_min = 0.0;
  double x_max = 0.0;
};

enum class RowPlacement {
  regular,  // x = k * plant_spacing, k = 0 .. plants_per_row - 1 (engrais1)
  random,   // x uniform in [0, row_length], rejection on min_plant_distance (engrais2..4)
};

struct FieldGeneratorParams {
  std::string name = "generated";
  double row_spacing = 1.0;  // D; row k lies at y = k * D - D / 2, lanes at 0, D, ...
  int row_count = 6;
  double row_length = 10.0;
  RowPlacement placement = RowPlacement::random;
  int plants_per_row = 40;          // regular: the count; random: candidates per row
  double plant_spacing = 0.3;       // regular only: pitch along x
  double lateral_jitter = 0.0;      // y uniform in +-this around the row line
  double min_plant_distance = 0.0;  // random: 2-D distance to the plants already in the row
  // Allowed x per row (holes are what is left out); a missing or empty entry allows the whole
  // row. A candidate falling in a hole is dropped but still counts toward plants_per_row, as in
  // the original engrais4 generator, so holed rows hold fewer plants.
  std::vector<std::vector<XSpan>> row_spans;
  int weed_count = 0;
  double weed_x_min = 0.0;
  double weed_x_max = 10.0;
  double weed_y_min = 0.0;
  double weed_y_max = 0.0;
  double weed_min_plant_distance = 0.15;    // to every crop and every earlier weed
  double weed_min_row_line_distance = 0.0;  // weeds stay strictly farther from each row line
  double radius = 0.02;                     // stem radius of every plant
  long max_attempts = 10'000'000;           // rejection-sampling guard; throws when exceeded
};

// The rule of paper field `which` (1..4); throws std::invalid_argument otherwise.
FieldGeneratorParams paper_generator_params(int which);

// Deterministic for a given rng state. Throws std::invalid_argument for inconsistent
// parameters (naming the field) and std::runtime_error when rejection sampling cannot place
// the requested plants within max_attempts.
Field generate_field(const FieldGeneratorParams& params, std::mt19937_64& rng);

}  // namespace engrais::sim
