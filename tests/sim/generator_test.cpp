#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "engrais/sim/field.hpp"
#include "engrais/sim/field_generator.hpp"

namespace es = engrais::sim;

namespace {

const std::filesystem::path kFields = ENGRAIS_FIELDS_DIR;

struct RowStats {
  std::size_t count = 0;
  double x_min = 1e9, x_max = -1e9, max_dy = 0.0, min_dist = 1e9, max_gap = 0.0;
};

struct FieldStats {
  std::map<int, RowStats> rows;
  std::size_t weeds = 0;
  double weed_x_min = 1e9, weed_x_max = -1e9, weed_y_min = 1e9, weed_y_max = -1e9;
  double weed_min_dist = 1e9, weed_min_line = 1e9;
};

// The statistics the generation rules constrain, computed the same way for a paper CSV and a
// generated field.
FieldStats stats_of(const es::Field& f, double D) {
  FieldStats s;
  std::map<int, std::vector<es::Plant>> rows;
  std::vector<es::Plant> weeds;
  for (const es::Plant& p : f.plants) {
    if (p.kind == es::PlantKind::crop) {
      rows[static_cast<int>(std::lround((p.y + D / 2) / D))].push_back(p);
    } else {
      weeds.push_back(p);
    }
  }
  for (auto& [k, v] : rows) {
    RowStats& r = s.rows[k];
    r.count = v.size();
    std::vector<double> xs;
    for (std::size_t i = 0; i < v.size(); ++i) {
      xs.push_back(v[i].x);
      r.max_dy = std::max(r.max_dy, std::abs(v[i].y - (k * D - D / 2)));
      for (std::size_t j = i + 1; j < v.size(); ++j) {
        r.min_dist = std::min(r.min_dist, std::hypot(v[i].x - v[j].x, v[i].y - v[j].y));
      }
    }
    std::sort(xs.begin(), xs.end());
    r.x_min = xs.front();
    r.x_max = xs.back();
    for (std::size_t i = 1; i < xs.size(); ++i) r.max_gap = std::max(r.max_gap, xs[i] - xs[i - 1]);
  }
  s.weeds = weeds.size();
  for (const es::Plant& w : weeds) {
    s.weed_x_min = std::min(s.weed_x_min, w.x);
    s.weed_x_max = std::max(s.weed_x_max, w.x);
    s.weed_y_min = std::min(s.weed_y_min, w.y);
    s.weed_y_max = std::max(s.weed_y_max, w.y);
    for (const es::Plant& p : f.plants) {
      if (&p != &w && !(p.x == w.x && p.y == w.y)) {
        s.weed_min_dist = std::min(s.weed_min_dist, std::hypot(p.x - w.x, p.y - w.y));
      }
    }
    for (int k = 0; k < 6; ++k)
      s.weed_min_line = std::min(s.weed_min_line, std::abs(w.y - (k * D - D / 2)));
  }
  return s;
}

// Checks one field against rule `which`; used on the paper CSV and on generated fields alike.
void expect_rule(const es::Field& f, int which, const std::string& what) {
  SCOPED_TRACE(what);
  const double D = es::paper_generator_params(which).row_spacing;
  const FieldStats s = stats_of(f, D);
  ASSERT_EQ(s.rows.size(), 6U);
  for (const auto& [k, r] : s.rows) {
    ASSERT_GE(k, 0);
    ASSERT_LE(k, 5);
    EXPECT_GE(r.x_min, 0.0);
    switch (which) {
      case 1:
        EXPECT_EQ(r.count, 40U);
        EXPECT_EQ(r.max_dy, 0.0);
        EXPECT_NEAR(r.min_dist, 0.3, 1e-9);
        EXPECT_NEAR(r.max_gap, 0.3, 1e-9);
        EXPECT_NEAR(r.x_max, 11.7, 1e-9);
        break;
      case 2:
        EXPECT_EQ(r.count, 60U);
        EXPECT_LE(r.max_dy, 0.1);
        EXPECT_GE(r.min_dist, 0.1);
        EXPECT_LE(r.x_max, 10.0);
        EXPECT_LT(r.max_gap, 1.5);  // no holes
        break;
      case 3:
        EXPECT_EQ(r.count, 40U);
        EXPECT_LE(r.max_dy, 0.05);
        EXPECT_GE(r.min_dist, 0.15);
        EXPECT_LE(r.x_max, 10.0);
        EXPECT_LT(r.max_gap, 1.5);
        break;
      case 4: {
        EXPECT_LE(r.max_dy, 0.05);
        EXPECT_GE(r.min_dist, 0.15);
        EXPECT_LE(r.x_max, 25.0);
        // Full rows keep all 100 candidates; holed rows lose those that fell in a hole.
        const std::size_t allowed_m[] = {25, 10, 15, 10, 10, 25};
        const double hole[] = {0, 10, 10, 5, 0, 0};
        const auto k_idx = static_cast<std::size_t>(k);
        if (allowed_m[k_idx] == 25) {
          EXPECT_EQ(r.count, 100U);
        } else {
          const double expected = 100.0 * static_cast<double>(allowed_m[k_idx]) / 25.0;
          EXPECT_GT(static_cast<double>(r.count), expected - 20.0);  // > 4 sigma either way
          EXPECT_LT(static_cast<double>(r.count), expected + 20.0);
        }
        EXPECT_GE(r.max_gap, hole[k_idx] * 0.95);
        if (k == 4) {
          EXPECT_GE(r.x_min, 10.0);
          EXPECT_LE(r.x_max, 20.0);
        }
        break;
      }
    }
  }
  const std::size_t weeds[] = {0, 0, 50, 100};
  EXPECT_EQ(s.weeds, weeds[which - 1]);
  if (which == 3) {
    EXPECT_GE(s.weed_x_min, 0.0);
    EXPECT_LE(s.weed_x_max, 10.0);
    EXPECT_GE(s.weed_y_min, -0.45);
    EXPECT_LE(s.weed_y_max, 6.95);
    EXPECT_GE(s.weed_min_dist, 0.15);
  }
  if (which == 4) {
    EXPECT_LE(s.weed_x_max, 25.0);
    EXPECT_GE(s.weed_y_min, -0.3);
    EXPECT_LE(s.weed_y_max, 5.3);
    EXPECT_GE(s.weed_min_dist, 0.15);
    EXPECT_GT(s.weed_min_line, 0.15);
  }
}

}  // namespace

class GeneratorRule : public ::testing::TestWithParam<int> {};

TEST_P(GeneratorRule, PaperFieldFollowsTheRule) {
  const int which = GetParam();
  expect_rule(es::load_field("engrais" + std::to_string(which), kFields), which, "paper CSV");
}

TEST_P(GeneratorRule, GeneratedFieldsFollowTheRule) {
  const int which = GetParam();
  for (std::uint64_t seed : {1U, 2U, 3U}) {
    std::mt19937_64 rng(seed);
    const es::Field f = es::generate_field(es::paper_generator_params(which), rng);
    expect_rule(f, which, "seed " + std::to_string(seed));
    EXPECT_DOUBLE_EQ(f.layout.row_spacing, es::paper_generator_params(which).row_spacing);
    EXPECT_DOUBLE_EQ(f.layout.lane_y(0), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Paper, GeneratorRule, ::testing::Values(1, 2, 3, 4));

TEST(Generator, RegularRuleReproducesEngrais1Exactly) {
  std::mt19937_64 rng(99);
  const es::Field g = es::generate_field(es::paper_generator_params(1), rng);
  const es::Field f = es::load_field("engrais1", kFields);
  ASSERT_EQ(g.plants.size(), f.plants.size());
  for (std::size_t i = 0; i < g.plants.size(); ++i) {
    EXPECT_NEAR(g.plants[i].x, f.plants[i].x, 1e-9);
    EXPECT_NEAR(g.plants[i].y, f.plants[i].y, 1e-12);
  }
}

TEST(Generator, SameSeedSameField) {
  std::mt19937_64 a(42), b(42), c(43);
  const auto fa = es::generate_field(es::paper_generator_params(4), a);
  const auto fb = es::generate_field(es::paper_generator_params(4), b);
  const auto fc = es::generate_field(es::paper_generator_params(4), c);
  ASSERT_EQ(fa.plants.size(), fb.plants.size());
  for (std::size_t i = 0; i < fa.plants.size(); ++i) {
    EXPECT_EQ(fa.plants[i].x, fb.plants[i].x);
    EXPECT_EQ(fa.plants[i].y, fb.plants[i].y);
  }
  EXPECT_NE(fa.plants[0].x, fc.plants[0].x);
}

TEST(Generator, CustomParametersAndErrors) {
  es::FieldGeneratorParams p;
  p.row_spacing = 0.75;
  p.row_count = 4;
  p.row_length = 30;
  p.plants_per_row = 50;
  p.lateral_jitter = 0.02;
  p.min_plant_distance = 0.2;
  std::mt19937_64 rng(5);
  const es::Field f = es::generate_field(p, rng);
  EXPECT_EQ(f.crop_count(), 200U);
  const es::FieldLayout derived = es::derive_layout(f.plants);
  EXPECT_EQ(derived.row_count, 4);
  EXPECT_NEAR(derived.row_spacing, 0.75, 0.01);

  p.min_plant_distance = 5.0;  // impossible
  p.max_attempts = 10000;
  EXPECT_THROW(es::generate_field(p, rng), std::runtime_error);
  EXPECT_THROW(es::paper_generator_params(5), std::invalid_argument);
  p = {};
  p.row_spacing = -1;
  EXPECT_THROW(es::generate_field(p, rng), std::invalid_argument);
}

TEST(GeneratedFieldSpec, DrawsWithThePaperRuleAndSeed) {
  std::mt19937_64 rng(7);
  const es::Field direct = es::generate_field(es::paper_generator_params(3), rng);
  const es::Field f = es::load_field("generated:engrais3:7", kFields);
  EXPECT_EQ(f.name, "engrais3-gen7");
  EXPECT_EQ(f.source, "generated");
  ASSERT_EQ(f.plants.size(), direct.plants.size());
  for (std::size_t i = 0; i < f.plants.size(); ++i) {
    EXPECT_EQ(f.plants[i].x, direct.plants[i].x);
    EXPECT_EQ(f.plants[i].y, direct.plants[i].y);
  }
  expect_rule(f, 3, "generated:engrais3:7");
  EXPECT_EQ(es::load_field("generated:engrais2", kFields).name, "engrais2-gen1");
  EXPECT_NE(es::load_field("generated:engrais2:2", kFields).plants[0].x,
            es::load_field("generated:engrais2:3", kFields).plants[0].x);
}

TEST(GeneratedFieldSpec, MalformedSpecsAreNamed) {
  const auto error_of = [](const std::string& spec) -> std::string {
    try {
      es::load_field(spec, kFields);
    } catch (const es::FieldError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of("generated:engrais5:1").find("unknown generation rule 'engrais5'"),
            std::string::npos);
  EXPECT_NE(error_of("generated:").find("unknown generation rule ''"), std::string::npos);
  EXPECT_NE(error_of("generated:engrais2:x7").find("seed 'x7'"), std::string::npos);
  EXPECT_NE(error_of("generated:engrais2:-1").find("seed '-1'"), std::string::npos);
  EXPECT_NE(error_of("generated:engrais2:").find("seed ''"), std::string::npos);
  EXPECT_NE(error_of("generated:engrais2:3:4").find("generated:engrais2:3:4:0:"),
            std::string::npos);
}
