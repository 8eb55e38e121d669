#include "engrais/sim/field_family.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace engrais::sim {
namespace {

constexpr double kWeedClearance = 0.05;  // centre to centre: two 2 cm stems plus a centimetre
constexpr double kLineStep = 0.25;       // m between the samples of the row and lane lines

// A point `d` to the left of the field's reference line (lane 0's centre), `s` along it.
geometry::Point2 field_point(double curvature, double s, double d) {
  if (curvature == 0.0) return {s, d};
  const double heading = curvature * s;
  return {std::sin(heading) / curvature - d * std::sin(heading),
          (1.0 - std::cos(heading)) / curvature + d * std::cos(heading)};
}

double row_offset(const FamilyParams& p, int row) {
  return (row - 0.5) * p.row_spacing;
}

bool in_hole(const FamilyParams& p, int row, double s) {
  for (const FamilyHole& h : p.holes) {
    const bool right = row == h.lane && h.side != FamilyHole::Side::left;
    const bool left = row == h.lane + 1 && h.side != FamilyHole::Side::right;
    if ((right || left) && s >= h.from && s <= h.from + h.length) return true;
  }
  return false;
}

std::string number(double v, const char* format = "%.3f") {
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

const char* side_name(FamilyHole::Side side) {
  switch (side) {
    case FamilyHole::Side::right:
      return "right";
    case FamilyHole::Side::left:
      return "left";
    case FamilyHole::Side::both:
      break;
  }
  return "both";
}

std::vector<std::pair<std::string, std::string>> describe(const FamilyParams& p) {
  std::string holes = std::to_string(p.holes.size());
  for (std::size_t i = 0; i < p.holes.size(); ++i) {
    const FamilyHole& h = p.holes[i];
    holes += (i ? "; " : ": ") + number(h.length, "%.1f") + " m " + side_name(h.side) +
             " row(s) of lane " + std::to_string(h.lane) + " at " + number(h.from, "%.1f") + " m";
  }
  return {{"row_spacing_m", number(p.row_spacing)},
          {"plant_spacing_m", number(p.plant_spacing)},
          {"jitter_m", number(p.jitter)},
          {"rows", std::to_string(p.row_count)},
          {"row_length_m", number(p.row_length, "%.1f")},
          {"radius_m", p.radius == 0.0 ? std::string("straight") : number(p.radius, "%.0f")},
          {"ragged_m", number(p.ragged, "%.2f")},
          {"holes", holes},
          {"weeds", std::to_string(p.weed_count)}};
}

}  // namespace

FamilyParams draw_family_params(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  const auto integer = [&](int lo, int hi) {  // inclusive
    return std::min(hi, lo + static_cast<int>(std::floor(unit(rng) * (hi - lo + 1))));
  };
  FamilyParams p;
  p.row_spacing = uniform(0.9, 1.6);
  p.plant_spacing = uniform(0.1, 0.9);
  p.jitter = uniform(0.0, 0.07);
  p.row_count = integer(4, 12);
  p.row_length = uniform(10.0, 60.0);
  if (unit(rng) >= 1.0 / 3.0) {
    const double radius = 100.0 * std::pow(10.0, unit(rng));  // log-uniform 100 .. 1000
    p.radius = unit(rng) < 0.5 ? -radius : radius;
  }
  p.ragged = uniform(0.0, 2.0);
  for (int k = 0; k < p.row_count; ++k) {
    p.row_start.push_back(uniform(0.0, p.ragged));
    p.row_end.push_back(p.row_length - uniform(0.0, p.ragged));
  }
  // Lane 0 starts at 0 along the field, where a robot at the origin stands.
  const double first = std::min(p.row_start[0], p.row_start[1]);
  for (int k = 0; k < p.row_count; ++k) {
    p.row_start[static_cast<std::size_t>(k)] -= first;
    p.row_end[static_cast<std::size_t>(k)] -= first;
  }
  const int holes = integer(0, 1 + static_cast<int>(p.row_length / 10.0));
  for (int i = 0; i < holes; ++i) {
    FamilyHole h;
    h.lane = integer(0, p.row_count - 2);
    h.side = static_cast<FamilyHole::Side>(integer(0, 2));
    h.length = uniform(0.5, 3.0);
    h.from = uniform(-first, p.row_length - first - h.length);
    p.holes.push_back(h);
  }
  p.weed_count = integer(0, 400);
  return p;
}

Field build_family_field(const FamilyParams& p, std::mt19937_64& rng, const std::string& name) {
  const auto bad = [&](const std::string& what) {
    throw std::invalid_argument("build_family_field(" + name + "): " + what);
  };
  if (p.row_count < 2) bad("row_count must be >= 2");
  if (p.row_start.size() != static_cast<std::size_t>(p.row_count) ||
      p.row_end.size() != p.row_start.size())
    bad("row_start and row_end need one entry per row");
  if (!(p.row_spacing > 0.0) || !(p.plant_spacing > 0.0) || !(p.jitter >= 0.0))
    bad("row_spacing and plant_spacing must be positive, jitter >= 0");
  if (!(p.stem_radius > 0.0)) bad("stem_radius must be positive");
  const double curvature = p.radius == 0.0 ? 0.0 : 1.0 / p.radius;
  const double s_min = *std::min_element(p.row_start.begin(), p.row_start.end()) - 1.5;
  const double s_max = *std::max_element(p.row_end.begin(), p.row_end.end()) + 1.5;
  const double outer = std::max(std::abs(row_offset(p, 0)), row_offset(p, p.row_count - 1));
  if (std::abs(curvature) * std::max(std::abs(s_min), s_max) >= 1.4 ||
      std::abs(curvature) * outer >= 0.5)
    bad("the bend is too sharp for rows along +x (radius " + number(p.radius, "%.0f") + " m)");

  Field field;
  field.name = name;
  field.source = "generated";
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  const double along_jitter = std::min(p.jitter, 0.25 * p.plant_spacing);
  std::vector<RowExtent> extents;
  for (int k = 0; k < p.row_count; ++k) {
    const double d = row_offset(p, k);
    // The pitch is the row's own: an outer row of a bend is longer than the reference line.
    const double stretch = 1.0 - curvature * d;
    const auto kk = static_cast<std::size_t>(k);
    RowExtent extent{std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()};
    for (double u = p.row_start[kk] * stretch; u <= p.row_end[kk] * stretch + 1e-9;
         u += p.plant_spacing) {
      const double s = (u + uniform(-along_jitter, along_jitter)) / stretch;
      const double across = uniform(-p.jitter, p.jitter);
      if (in_hole(p, k, s)) continue;
      const geometry::Point2 at = field_point(curvature, s, d + across);
      field.plants.push_back({at.x, at.y, PlantKind::crop, p.stem_radius});
      field.row_ids.push_back(k);
      extent.x_first = std::min(extent.x_first, at.x);
      extent.x_last = std::max(extent.x_last, at.x);
    }
    if (!std::isfinite(extent.x_first)) bad("row " + std::to_string(k) + " has no crop");
    extents.push_back(extent);
  }

  const std::size_t crops = field.plants.size();
  const double d_low = row_offset(p, 0) - 0.5 * p.row_spacing;
  const double d_high = row_offset(p, p.row_count - 1) + 0.5 * p.row_spacing;
  const double first = *std::min_element(p.row_start.begin(), p.row_start.end()) - 1.0;
  const double last = *std::max_element(p.row_end.begin(), p.row_end.end()) + 1.0;
  long attempts = 0;
  for (int w = 0; w < p.weed_count;) {
    if (++attempts > 1'000'000) bad("could not place the weeds clear of the crops");
    const geometry::Point2 at =
        field_point(curvature, uniform(first, last), uniform(d_low, d_high));
    const bool clear = std::none_of(field.plants.begin(), field.plants.end(), [&](const Plant& o) {
      return std::hypot(o.x - at.x, o.y - at.y) < kWeedClearance;
    });
    if (!clear) continue;
    field.plants.push_back({at.x, at.y, PlantKind::weed, p.stem_radius});
    field.row_ids.push_back(-1);
    ++w;
  }

  FieldLayout& layout = field.layout;
  layout.row_spacing = p.row_spacing;
  layout.first_row_y = row_offset(p, 0);
  layout.row_count = p.row_count;
  layout.crop_x_min = std::numeric_limits<double>::infinity();
  layout.crop_x_max = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < crops; ++i) {
    layout.crop_x_min = std::min(layout.crop_x_min, field.plants[i].x);
    layout.crop_x_max = std::max(layout.crop_x_max, field.plants[i].x);
  }
  // The true lines, sampled densely along the field (a 0.25 m chord of a 100 m arc is 0.08 mm
  // off it), rather than fitted to the jittered crops.
  const auto sampled = [&](double d) {
    // Samples on whole steps from 0, so that the lines pass exactly through the start of lane 0.
    std::vector<geometry::Point2> points;
    for (auto k = static_cast<long>(std::floor(s_min / kLineStep));
         k <= static_cast<long>(std::ceil(s_max / kLineStep)); ++k)
      points.push_back(field_point(curvature, static_cast<double>(k) * kLineStep, d));
    return XCurve(std::move(points));
  };
  for (int k = 0; k < p.row_count; ++k) layout.row_lines.push_back(sampled(row_offset(p, k)));
  for (int k = 0; k + 1 < p.row_count; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    layout.lane_lines.push_back({sampled(k * p.row_spacing),
                                 std::min(extents[kk].x_first, extents[kk + 1].x_first),
                                 std::max(extents[kk].x_last, extents[kk + 1].x_last)});
  }
  field.drawn = describe(p);
  return field;
}

Field family_field(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const FamilyParams params = draw_family_params(rng);
  return build_family_field(params, rng, "family-gen" + std::to_string(seed));
}

}  // namespace engrais::sim
