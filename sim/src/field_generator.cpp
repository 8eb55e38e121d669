#include "engrais/sim/field_generator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace engrais::sim {

FieldGeneratorParams paper_generator_params(int which) {
  FieldGeneratorParams p;
  p.name = "engrais" + std::to_string(which);
  switch (which) {
    case 1:
      p.row_spacing = 1.5;
      p.placement = RowPlacement::regular;
      p.plants_per_row = 40;
      p.plant_spacing = 0.3;
      p.row_length = 11.7;
      break;
    case 2:
      p.plants_per_row = 60;
      p.lateral_jitter = 0.10;
      p.min_plant_distance = 0.10;
      break;
    case 3:
      p.row_spacing = 1.3;
      p.plants_per_row = 40;
      p.lateral_jitter = 0.05;
      p.min_plant_distance = 0.15;
      p.weed_count = 50;
      p.weed_x_max = 10.0;
      // From the outer edge of the first row band plus 0.15 m to the same margin on the last.
      p.weed_y_min = -p.row_spacing / 2 + 0.05 + 0.15;
      p.weed_y_max = 6 * p.row_spacing - p.row_spacing / 2 - 0.05 - 0.15;
      break;
    case 4:
      p.row_length = 25.0;
      p.plants_per_row = 100;
      p.lateral_jitter = 0.05;
      p.min_plant_distance = 0.15;
      p.row_spans = {{}, {{0, 5}, {15, 20}}, {{0, 10}, {20, 25}}, {{0, 5}, {10, 15}}, {{10, 20}},
                     {}};
      p.weed_count = 100;
      p.weed_x_max = 25.0;
      p.weed_y_min = -0.3;
      p.weed_y_max = 5.3;
      p.weed_min_row_line_distance = 0.15;
      break;
    default:
      throw std::invalid_argument("paper_generator_params: field " + std::to_string(which) +
                                  " does not exist (1..4)");
  }
  return p;
}

namespace {

bool allowed(const std::vector<std::vector<XSpan>>& spans, int row, double x) {
  const auto r = static_cast<std::size_t>(row);
  if (r >= spans.size() || spans[r].empty()) return true;
  return std::any_of(spans[r].begin(), spans[r].end(),
                     [x](const XSpan& s) { return x >= s.x_min && x <= s.x_max; });
}

bool clear_of(const std::vector<Plant>& plants, std::size_t from, double x, double y, double d) {
  for (std::size_t i = from; i < plants.size(); ++i) {
    const double dx = plants[i].x - x, dy = plants[i].y - y;
    if (dx * dx + dy * dy < d * d) return false;
  }
  return true;
}

}  // namespace

Field generate_field(const FieldGeneratorParams& p, std::mt19937_64& rng) {
  const auto bad = [&](const std::string& what) {
    throw std::invalid_argument("generate_field(" + p.name + "): " + what);
  };
  if (!(p.row_spacing > 0.0)) bad("row_spacing must be positive");
  if (p.row_count < 2) bad("row_count must be >= 2");
  if (!(p.row_length > 0.0)) bad("row_length must be positive");
  if (p.plants_per_row < 1) bad("plants_per_row must be >= 1");
  if (!(p.lateral_jitter >= 0.0) || !(p.min_plant_distance >= 0.0)) bad("negative jitter/spacing");
  if (!(p.radius > 0.0)) bad("radius must be positive");
  if (p.weed_count < 0) bad("weed_count must be >= 0");
  if (p.weed_count > 0 && (!(p.weed_x_max >= p.weed_x_min) || !(p.weed_y_max >= p.weed_y_min))) {
    bad("empty weed area");
  }

  Field field;
  field.name = p.name;
  field.source = "generated";
  const double D = p.row_spacing;
  long attempts = 0;
  const auto count_attempt = [&] {
    if (++attempts > p.max_attempts) {
      throw std::runtime_error("generate_field(" + p.name + "): could not place the plants in " +
                               std::to_string(p.max_attempts) + " attempts");
    }
  };
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };

  for (int row = 0; row < p.row_count; ++row) {
    const double line = row * D - D / 2.0;
    const std::size_t row_start = field.plants.size();
    for (int k = 0; k < p.plants_per_row;) {
      count_attempt();
      double x = 0.0;
      if (p.placement == RowPlacement::regular) {
        x = k * p.plant_spacing;
      } else {
        x = uniform(0.0, p.row_length);
      }
      const double y =
          p.lateral_jitter > 0.0 ? uniform(line - p.lateral_jitter, line + p.lateral_jitter) : line;
      if (p.placement == RowPlacement::random &&
          !clear_of(field.plants, row_start, x, y, p.min_plant_distance)) {
        continue;  // a spacing rejection does not count toward the row's candidates
      }
      ++k;
      if (allowed(p.row_spans, row, x)) field.plants.push_back({x, y, PlantKind::crop, p.radius});
    }
  }

  for (int w = 0; w < p.weed_count;) {
    count_attempt();
    const double x = uniform(p.weed_x_min, p.weed_x_max);
    const double y = uniform(p.weed_y_min, p.weed_y_max);
    if (!clear_of(field.plants, 0, x, y, p.weed_min_plant_distance)) continue;
    if (p.weed_min_row_line_distance > 0.0) {
      bool near_line = false;
      for (int row = 0; row < p.row_count; ++row) {
        near_line |= std::abs(y - (row * D - D / 2.0)) <= p.weed_min_row_line_distance;
      }
      if (near_line) continue;
    }
    field.plants.push_back({x, y, PlantKind::weed, p.radius});
    ++w;
  }

  if (field.crop_count() == 0) bad("the row spans leave no crop");
  field.layout.row_spacing = D;
  field.layout.first_row_y = -D / 2.0;
  field.layout.row_count = p.row_count;
  bool first = true;
  for (const Plant& pl : field.plants) {
    if (pl.kind != PlantKind::crop) continue;
    field.layout.crop_x_min = first ? pl.x : std::min(field.layout.crop_x_min, pl.x);
    field.layout.crop_x_max = first ? pl.x : std::max(field.layout.crop_x_max, pl.x);
    first = false;
  }
  return field;
}

}  // namespace engrais::sim
