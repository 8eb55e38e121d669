// The parametric field family: reproducible from its seed, parameters within the documented
// ranges, crops on their true row lines, weeds off the crop stems, lane 0 starting at the origin.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "engrais/sim/field.hpp"
#include "engrais/sim/field_family.hpp"
#include "engrais/sim/scoring.hpp"

namespace es = engrais::sim;

TEST(FieldFamily, SameSeedSameFieldOtherSeedOtherField) {
  const es::Field a = es::family_field(7), b = es::family_field(7), c = es::family_field(8);
  ASSERT_EQ(a.plants.size(), b.plants.size());
  for (std::size_t i = 0; i < a.plants.size(); ++i) {
    EXPECT_EQ(a.plants[i].x, b.plants[i].x);
    EXPECT_EQ(a.plants[i].y, b.plants[i].y);
  }
  EXPECT_EQ(a.drawn, b.drawn);
  EXPECT_NE(a.drawn, c.drawn);
  EXPECT_EQ(a.name, "family-gen7");
  const es::Field spec = es::load_field("generated:family:7", ".");
  EXPECT_EQ(spec.name, "family-gen7");
  EXPECT_EQ(spec.plants.size(), a.plants.size());
}

TEST(FieldFamily, DrawnParametersStayInTheirRanges) {
  std::mt19937_64 rng(2024);
  int straight = 0, curved = 0, holed = 0, weedless = 0, both_sides = 0;
  double spacing_lo = 9, spacing_hi = 0, pitch_lo = 9, pitch_hi = 0;
  for (int i = 0; i < 600; ++i) {
    const es::FamilyParams p = es::draw_family_params(rng);
    EXPECT_GE(p.row_spacing, 0.9);
    EXPECT_LE(p.row_spacing, 1.6);
    EXPECT_GE(p.plant_spacing, 0.1);
    EXPECT_LE(p.plant_spacing, 0.9);
    EXPECT_GE(p.jitter, 0.0);
    EXPECT_LE(p.jitter, 0.07);
    EXPECT_GE(p.row_count, 4);
    EXPECT_LE(p.row_count, 12);
    EXPECT_GE(p.row_length, 10.0);
    EXPECT_LE(p.row_length, 60.0);
    EXPECT_TRUE(p.radius == 0.0 || std::abs(p.radius) >= 100.0) << p.radius;
    EXPECT_LE(std::abs(p.radius), 1000.0);
    EXPECT_LE(p.ragged, 2.0);
    EXPECT_GE(p.weed_count, 0);
    EXPECT_LE(p.weed_count, 400);
    EXPECT_EQ(std::min(p.row_start[0], p.row_start[1]), 0.0);  // lane 0 starts at the origin
    for (int k = 0; k < p.row_count; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const double first = *std::min_element(p.row_start.begin(), p.row_start.end());
      EXPECT_LE(p.row_start[kk] - first, p.ragged + 1e-12);
      EXPECT_GE(p.row_end[kk] - p.row_start[kk], p.row_length - 2 * p.ragged - 1e-9);
    }
    for (const auto& h : p.holes) {
      EXPECT_GE(h.length, 0.5);
      EXPECT_LE(h.length, 3.0);
      EXPECT_GE(h.lane, 0);
      EXPECT_LE(h.lane, p.row_count - 2);
      both_sides += h.side == es::FamilyHole::Side::both;
    }
    (p.radius == 0.0 ? straight : curved)++;
    holed += !p.holes.empty();
    weedless += p.weed_count < 20;
    spacing_lo = std::min(spacing_lo, p.row_spacing);
    spacing_hi = std::max(spacing_hi, p.row_spacing);
    pitch_lo = std::min(pitch_lo, p.plant_spacing);
    pitch_hi = std::max(pitch_hi, p.plant_spacing);
  }
  // The ranges are used, not only respected.
  EXPECT_GT(straight, 120);
  EXPECT_GT(curved, 320);
  EXPECT_GT(holed, 300);
  EXPECT_GT(both_sides, 50);
  EXPECT_GT(weedless, 5);
  EXPECT_LT(spacing_lo, 0.92);
  EXPECT_GT(spacing_hi, 1.58);
  EXPECT_LT(pitch_lo, 0.12);
  EXPECT_GT(pitch_hi, 0.88);
}

TEST(FieldFamily, CropsOnTheirRowsWeedsOffTheStemsLaneZeroAtTheOrigin) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const es::Field f = es::family_field(seed);
    const auto& L = f.layout;
    ASSERT_TRUE(L.has_lines()) << seed;
    ASSERT_EQ(f.row_ids.size(), f.plants.size());
    EXPECT_EQ(static_cast<int>(L.row_lines.size()), L.row_count);
    EXPECT_EQ(static_cast<int>(L.lane_lines.size()), L.row_count - 1);
    double jitter = 0.0;
    for (const auto& [key, value] : f.drawn)
      if (key == "jitter_m") jitter = std::stod(value);
    std::size_t weeds = 0;
    for (std::size_t i = 0; i < f.plants.size(); ++i) {
      const es::Plant& p = f.plants[i];
      if (p.kind == es::PlantKind::weed) {
        ++weeds;
        EXPECT_EQ(f.row_ids[i], -1);
        for (const es::Plant& o : f.plants) {
          if (&o == &p) continue;
          ASSERT_GE(std::hypot(o.x - p.x, o.y - p.y), 0.05) << seed;
        }
        continue;
      }
      const auto row = static_cast<std::size_t>(f.row_ids[i]);
      // Across the row up to the jitter; along it the line does not care.
      EXPECT_LE(L.row_lines.at(row).distance_to(p.x, p.y), jitter + 1e-3) << seed;
    }
    EXPECT_EQ(std::to_string(weeds), f.drawn.back().second) << seed;
    EXPECT_NEAR(L.lane(0).centre.y_at(0.0), 0.0, 1e-9) << seed;
    EXPECT_NEAR(L.lane(0).centre.heading_at(0.1), 0.0, 0.01) << seed;
    EXPECT_NEAR(L.lane(0).x_start, 0.0, f.drawn.size() ? 1.0 : 0.0) << seed;
    EXPECT_EQ(L.lane_at(1.0, L.lane(0).centre.y_at(1.0)), 0);
  }
}

TEST(FieldFamily, ABendTooSharpForTheGeometryIsRefused) {
  std::mt19937_64 rng(1);
  es::FamilyParams p = es::draw_family_params(rng);
  p.radius = 20.0;
  p.row_length = 60.0;
  p.row_end.assign(p.row_end.size(), 60.0);
  EXPECT_THROW(es::build_family_field(p, rng, "sharp"), std::invalid_argument);
}

// A robot on the lane centre lines, lane after lane (turning in the headland past both lanes'
// ends), drives every lane and crushes nothing on any field of the family: the scorer's lanes and
// the crops agree, and a centred robot clears the rows even at D = 0.9 m with 7 cm of jitter.
TEST(FieldFamily, DrivingTheLaneCentresSucceeds) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const es::Field f = es::family_field(seed);
    const es::PlantIndex index(f);
    es::Scorer scorer(f, index);
    const auto& L = f.layout;
    double t = 0.0;
    const auto at = [&](int k, double x) {
      const es::XCurve& c = L.lane_lines[static_cast<std::size_t>(k)].centre;
      scorer.update(t += 0.05, {x, c.y_at(x), c.heading_at(x)});
    };
    for (int k = 0; k < L.lane_count(); ++k) {
      const es::LaneLine& lane = L.lane(k);
      const double before = lane.x_start - 0.6, after = lane.x_end + 0.6;
      // The headland turn happens beyond the ends of both lanes it joins.
      const es::LaneLine& next = L.lane(std::min(k + 1, L.lane_count() - 1));
      const double turn =
          k % 2 == 0 ? std::max(after, next.x_end + 0.8) : std::min(before, next.x_start - 0.8);
      if (k % 2 == 0) {
        for (double x = before; x <= turn; x += 0.05) at(k, x);
      } else {
        for (double x = after; x >= turn; x -= 0.05) at(k, x);
      }
    }
    const es::Score s = scorer.score();
    EXPECT_TRUE(s.crushed.empty()) << seed << ": " << s.crushed.size() << " crushed";
    EXPECT_EQ(s.lanes_driven_count(), static_cast<std::size_t>(L.lane_count())) << seed;
    EXPECT_LT(s.mse, 1e-8) << seed;
  }
}
