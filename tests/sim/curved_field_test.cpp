// Fields whose rows bow or end at different x: loading (with and without row ids), the lanes'
// centre lines, and scoring against them; the paper fields' nominal scoring stays as it was.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "engrais/sim/field.hpp"
#include "engrais/sim/field_lines.hpp"
#include "engrais/sim/scoring.hpp"

namespace es = engrais::sim;
using engrais::geometry::Pose2;

namespace {

const std::filesystem::path kFields = ENGRAIS_FIELDS_DIR;

// Four rows bent on concentric arcs of radius `radius` (centre at (0, radius)), 0.2 m apart along
// the row with +-2 cm of alternating jitter, row k from x = start[k] to x = 24.
struct Bowed {
  double radius = 120.0;
  double spacing = 1.0;
  double start[4] = {0.0, 0.0, 0.0, 0.0};
  double row_y(int k, double x) const {
    const double r = radius - (k - 0.5) * spacing;  // row k lies (k - 0.5) D left of lane 0
    return radius - std::sqrt(r * r - x * x);
  }
  double lane_y(int k, double x) const {
    const double r = radius - k * spacing;
    return radius - std::sqrt(r * r - x * x);
  }
  std::string csv(bool with_rows) const {
    std::ostringstream o;
    o << (with_rows ? "x,y,kind,radius,row\n" : "x,y,kind,radius\n");
    for (int k = 0; k < 4; ++k) {
      int i = 0;
      for (double x = start[k]; x <= 24.0 + 1e-9; x += 0.2, ++i) {
        o << x << ',' << row_y(k, x) + (i % 2 ? 0.02 : -0.02) << ",crop,0.02";
        if (with_rows) o << ',' << 10 + k;  // ids are labels, not indices
        o << '\n';
      }
    }
    o << "12.0," << lane_y(1, 12.0) << ",weed,0.02" << (with_rows ? ",\n" : "\n");
    return o.str();
  }
};

es::Field parse(const std::string& text) {
  std::istringstream in(text);
  return es::parse_field_csv(in, "bowed.csv");
}

// Drives lane `k` of `field` from x0 to x1 along `y_of(x)`, heading along the path, at 20 Hz.
template <typename Path>
es::Score drive(const es::Field& field, double x0, double x1, Path y_of) {
  const es::PlantIndex index(field);
  es::Scorer scorer(field, index);
  double t = 0.0;
  for (double x = x0; x <= x1 + 1e-9; x += 0.01, t += 0.05) {
    const double yaw = std::atan2(y_of(x + 0.01) - y_of(x), 0.01);
    scorer.update(t, {x, y_of(x), yaw});
  }
  return scorer.score();
}

}  // namespace

TEST(CurvedField, RowIdsGiveLanesAlongTheBow) {
  const Bowed b;
  const es::Field f = parse(b.csv(true));
  ASSERT_TRUE(f.layout.has_lines());
  EXPECT_EQ(f.layout.row_count, 4);
  EXPECT_EQ(f.row_ids.size(), f.plants.size());
  EXPECT_EQ(f.row_ids.back(), -1);  // the weed
  EXPECT_NEAR(f.layout.row_spacing, 1.0, 0.01);
  for (int k = 0; k < 3; ++k) {
    for (double x : {1.0, 8.0, 16.0, 23.0}) {
      EXPECT_NEAR(f.layout.lane(k).centre.y_at(x), b.lane_y(k, x), 0.01) << k << " at " << x;
      EXPECT_EQ(f.layout.lane_at(x, b.lane_y(k, x)), k);
    }
  }
  EXPECT_EQ(f.layout.lane_at(12.0, b.row_y(0, 12.0) - 0.1), -1);
  EXPECT_EQ(f.layout.lane_at(12.0, b.row_y(3, 12.0) + 0.1), -1);
}

TEST(CurvedField, ABowedFieldWithoutRowIdsIsFoundAlongTheField) {
  // 2.4 m of bow over 24 m: the rows' y ranges overlap, which a split on y alone cannot undo.
  const Bowed b;
  ASSERT_GT(b.row_y(0, 24.0) - b.row_y(0, 0.0), 2.0);
  const es::Field f = parse(b.csv(false));
  EXPECT_TRUE(f.row_ids.empty());
  ASSERT_TRUE(f.layout.has_lines());
  EXPECT_EQ(f.layout.row_count, 4);
  for (int k = 0; k < 3; ++k) {
    for (double x : {2.0, 12.0, 22.0})
      EXPECT_NEAR(f.layout.lane(k).centre.y_at(x), b.lane_y(k, x), 0.01) << k << " at " << x;
  }
}

TEST(CurvedField, ScoredAgainstTheLaneCentreLine) {
  const Bowed b;
  const es::Field f = parse(b.csv(true));
  // On the centre line, 1 cm to its left: the lane counts and the MSE is that centimetre squared.
  const es::Score on = drive(f, -0.5, 24.5, [&](double x) { return b.lane_y(1, x) + 0.01; });
  EXPECT_EQ(on.lanes_driven, (std::vector<bool>{false, true, false}));
  EXPECT_TRUE(on.crushed.empty());
  EXPECT_NEAR(std::sqrt(on.mse), 0.01, 0.003);
  // A straight drive at lane 1's starting y leaves the lane as the rows bow away and crushes.
  const double y0 = b.lane_y(1, 0.0);
  const es::Score straight = drive(f, -0.5, 24.5, [&](double) { return y0; });
  EXPECT_EQ(straight.lanes_driven_count(), 0U);
  EXPECT_FALSE(straight.crushed.empty());
}

TEST(CurvedField, RaggedEndsGiveEachLaneItsOwnExtent) {
  // Straight rows y = -0.5 .. 2.5 (no bow): rows 2 and 3 start 2 m late.
  Bowed b;
  b.radius = 1e9;
  b.start[2] = b.start[3] = 2.0;
  const es::Field f = parse(b.csv(false));
  ASSERT_TRUE(f.layout.has_lines());
  EXPECT_NEAR(f.layout.lane(0).x_start, 0.0, 1e-9);
  EXPECT_NEAR(f.layout.lane(1).x_start, 0.0, 1e-9);  // row 1 starts at 0
  EXPECT_NEAR(f.layout.lane(2).x_start, 2.0, 1e-9);
  EXPECT_NEAR(f.layout.row_spacing, 1.0, 0.01);
  // Lane 2 entered at x = 2.4 counts; lane 1 entered there does not.
  const es::Score late2 = drive(f, 2.4, 24.5, [](double) { return 2.0; });
  EXPECT_EQ(late2.lanes_driven, (std::vector<bool>{false, false, true}));
  const es::Score late1 = drive(f, 2.4, 24.5, [](double) { return 1.0; });
  EXPECT_EQ(late1.lanes_driven_count(), 0U);
}

TEST(CurvedField, RowIdErrorsAreNamed) {
  std::istringstream weed_with_row("x,y,kind,radius,row\n0,0,crop,0.02,1\n0,1,weed,0.02,2\n");
  EXPECT_THROW(es::parse_field_csv(weed_with_row, "w.csv"), es::FieldError);
  std::istringstream crop_without("x,y,kind,radius,row\n0,0,crop,0.02,\n");
  try {
    es::parse_field_csv(crop_without, "c.csv");
    FAIL() << "a crop without a row id loaded";
  } catch (const es::FieldError& e) {
    EXPECT_NE(std::string(e.what()).find("c.csv:2: column 'row'"), std::string::npos) << e.what();
  }
}

TEST(CurvedField, RowIdsRoundTripThroughTheCsv) {
  const Bowed b;
  const es::Field f = parse(b.csv(true));
  const auto path = std::filesystem::temp_directory_path() / "engrais_bowed_roundtrip.csv";
  es::write_field_csv(f, path);
  const es::Field g = es::load_field_csv(path);
  std::filesystem::remove(path);
  ASSERT_EQ(g.row_ids.size(), f.row_ids.size());
  EXPECT_EQ(g.row_ids, f.row_ids);
  EXPECT_NEAR(g.layout.lane(2).centre.y_at(20.0), f.layout.lane(2).centre.y_at(20.0), 1e-9);
}

TEST(CurvedField, XCurveDistanceIsEuclidean) {
  const es::XCurve c({{0.0, 0.0}, {1.0, 1.0}, {2.0, 1.0}});
  EXPECT_NEAR(c.distance_to(0.0, 1.0), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(c.distance_to(1.5, 0.5), 0.5, 1e-12);
  EXPECT_NEAR(c.distance_to(5.0, 3.0), 2.0, 1e-12);  // along the continuation past the end
  EXPECT_NEAR(c.y_at(-1.0), -1.0, 1e-12);            // continued before the start
  EXPECT_THROW(es::XCurve({{0.0, 0.0}, {0.0, 1.0}}), std::invalid_argument);
}

// The old rule, restated: lanes at lane_y(k), floor((y - first_row_y) / D), the field's crop
// extent for every lane, error y - lane_y.
TEST(CurvedField, PaperFieldsScoreExactlyAsTheNominalRule) {
  for (int n = 1; n <= 4; ++n) {
    const es::Field f = es::load_field("engrais" + std::to_string(n), kFields);
    ASSERT_FALSE(f.layout.has_lines());
    const es::PlantIndex index(f);
    es::Scorer scorer(f, index);
    const auto& L = f.layout;
    double sq = 0.0;
    std::size_t count = 0;
    double t = 0.0;
    // A wobbly serpentine through the five lanes, each lane a pass, with a crossing in between.
    for (int k = 0; k < 5; ++k) {
      for (int i = 0; i <= 1400; ++i, t += 0.05) {
        const double u = -0.6 + i * (L.crop_x_max + 1.2) / 1400.0;
        const double x = k % 2 ? L.crop_x_max - u + -0.0 : u;
        const double y = L.lane_y(k) + 0.04 * std::sin(1.3 * x + k) + 0.003 * k;
        scorer.update(t, {x, y, k % 2 ? 3.14159 : 0.0});
        const int lane = static_cast<int>(std::floor((y - L.first_row_y) / L.row_spacing));
        if (lane >= 0 && lane < 5 && x >= L.crop_x_min + 1.0 && x <= L.crop_x_max - 1.0) {
          sq += (y - L.lane_y(lane)) * (y - L.lane_y(lane));
          ++count;
        }
      }
    }
    const es::Score s = scorer.score();
    EXPECT_EQ(s.mse_samples, count);
    EXPECT_EQ(s.mse, sq / static_cast<double>(count)) << "engrais" << n;
    EXPECT_EQ(s.lanes_driven_count(), 5U);
  }
}
