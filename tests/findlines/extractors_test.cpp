#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>

#include "engrais/findlines/line_extractor.hpp"
#include "engrais/findlines/pcl_ransac.hpp"
#include "scenes.hpp"

using namespace engrais::findlines;
using namespace engrais::findlines::testing;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

bool matches(const engrais::geometry::Line& l, const TrueLine& t, double db, double dangle_deg) {
  return std::abs(l.intercept - t.intercept) <= db &&
         std::abs(std::atan(l.slope) - std::atan(t.slope)) <= dangle_deg * kDeg;
}

// Whether the two rows next to the sensor (rows 2 and 3) are both found.
::testing::AssertionResult finds_nearest_rows(const Result& r, const Scene& s) {
  for (int k : {2, 3}) {
    const TrueLine t = row_in_sensor(s.row_y[static_cast<std::size_t>(k)], s.sensor);
    bool found = false;
    for (const auto& l : r.lines) found = found || matches(l, t, 0.02, 1.0);
    if (!found) {
      std::string msg = "row " + std::to_string(k) + " (b=" + std::to_string(t.intercept) +
                        ", a=" + std::to_string(t.slope) + ") not found in:";
      for (const auto& l : r.lines) {
        msg += " [a=" + std::to_string(l.slope) + " b=" + std::to_string(l.intercept) +
               " n=" + std::to_string(l.support) + "]";
      }
      return ::testing::AssertionFailure() << msg;
    }
  }
  return ::testing::AssertionSuccess();
}

class EachAlgorithm : public ::testing::TestWithParam<std::string_view> {};

std::string param_name(const ::testing::TestParamInfo<std::string_view>& info) {
  std::string s(info.param);
  for (auto& c : s) {
    if (c == '-') c = '_';
  }
  return s;
}

}  // namespace

TEST_P(EachAlgorithm, FindsTheTwoNearestRowsOnCleanScans) {
  const SceneSpec specs[] = {
      {1.5, 0.0, 0.0}, {1.0, 0.15, 10.0}, {1.3, -0.2, -20.0}, {1.5, 0.1, 20.0}};
  for (const auto& base : specs) {
    for (std::uint64_t seed : {1U, 2U}) {
      SceneSpec spec = base;
      spec.seed = seed;
      const Scene scene = make_scene(spec);
      auto ex = make_line_extractor(GetParam(), {}, seed);
      const Result r = ex->extract(scene.points);
      EXPECT_TRUE(finds_nearest_rows(r, scene))
          << "spacing " << spec.spacing << " lateral " << spec.lateral << " yaw " << spec.yaw_deg
          << " seed " << seed;
    }
  }
}

TEST_P(EachAlgorithm, FindsTheRowsDespiteWeedsBetweenThem) {
  for (std::uint64_t seed : {3U, 4U}) {
    SceneSpec spec{1.3, 0.1, 8.0};
    spec.weeds = 12;
    spec.seed = seed;
    const Scene scene = make_scene(spec);
    auto ex = make_line_extractor(GetParam(), {}, seed);
    EXPECT_TRUE(finds_nearest_rows(ex->extract(scene.points), scene)) << "seed " << seed;
  }
}

TEST_P(EachAlgorithm, FindsTheRowsDespiteGapsInARow) {
  for (std::uint64_t seed : {5U, 6U}) {
    SceneSpec spec{1.0, -0.1, -6.0};
    spec.gap_from = 1.2;  // a metre of row 3 missing just ahead of the sensor
    spec.gap_to = 2.2;
    spec.seed = seed;
    const Scene scene = make_scene(spec);
    auto ex = make_line_extractor(GetParam(), {}, seed);
    EXPECT_TRUE(finds_nearest_rows(ex->extract(scene.points), scene)) << "seed " << seed;
  }
}

TEST_P(EachAlgorithm, SameSeedSameLines) {
  // An earlier implementation seeded rand() from the wall clock.
  const Scene scene = make_scene({1.3, 0.05, 5.0, 6, 0.0, 0.0, 9});
  auto a = make_line_extractor(GetParam(), {}, 42);
  auto b = make_line_extractor(GetParam(), {}, 42);
  for (int call = 0; call < 2; ++call) {  // the second call also replays the remembered state
    const Result ra = a->extract(scene.points), rb = b->extract(scene.points);
    ASSERT_EQ(ra.lines.size(), rb.lines.size());
    EXPECT_EQ(ra.energy, rb.energy);
    for (std::size_t i = 0; i < ra.lines.size(); ++i) {
      EXPECT_EQ(ra.lines[i].slope, rb.lines[i].slope);
      EXPECT_EQ(ra.lines[i].intercept, rb.lines[i].intercept);
      EXPECT_EQ(ra.lines[i].support, rb.lines[i].support);
    }
  }
}

TEST_P(EachAlgorithm, EmptyAndInvalidInputGiveNoLines) {
  auto ex = make_line_extractor(GetParam(), {}, 1);
  EXPECT_TRUE(ex->extract({}).lines.empty());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const engrais::geometry::PointSet bad{
      {nan, 0.0, 1.0}, {inf, 1.0, 1.0}, {0.0, nan, 1.0}, {1.0, -inf, 1.0}, {nan, nan, 1.0}};
  const Result r = ex->extract(bad);
  EXPECT_TRUE(r.lines.empty());
  EXPECT_EQ(r.input_points, 0U);
  // An all-invalid scan through the filter's conversion, then a valid one still works.
  const std::vector<float> ranges(360, std::numeric_limits<float>::quiet_NaN());
  EXPECT_TRUE(engrais::lidar_filter::scan_to_points({ranges, -1.57, 0.0087, 0.1, 4.0}).empty());
  const Scene scene = make_scene({1.5, 0.0, 0.0});
  EXPECT_TRUE(finds_nearest_rows(ex->extract(scene.points), scene));
}

TEST_P(EachAlgorithm, BestEnergyNeverRisesWithMoreIterations) {
  // An earlier implementation kept the worse configuration's energy as the reference (pearl,
  // ruby) and returned the last iteration (the one-point variants): with one seed the first k
  // iterations are the same whatever max_iterations is, so the returned energy must not rise with
  // it.
  const Scene scene = make_scene({1.3, 0.1, 8.0, 8, 0.0, 0.0, 12});
  for (std::uint64_t seed : {1U, 2U}) {
    double previous = std::numeric_limits<double>::infinity();
    for (std::size_t k = 1; k <= 10; k += 3) {
      Params p;
      p.max_iterations = k;
      const Result r = make_line_extractor(GetParam(), p, seed)->extract(scene.points);
      // An emptied model once contributed -1e20; energies stay finite and non-negative.
      EXPECT_TRUE(std::isfinite(r.energy));
      EXPECT_GE(r.energy, 0.0);
      EXPECT_LE(r.energy, previous) << "max_iterations " << k << " seed " << seed;
      previous = r.energy;
    }
  }
}

TEST_P(EachAlgorithm, LinesAreFiniteWithTheirExtentAndSupport) {
  const Scene scene = make_scene({1.0, 0.0, 15.0, 10, 0.0, 0.0, 21});
  Params p;
  p.weighted_fit = true;
  auto ex = make_line_extractor(GetParam(), p, 3);
  EXPECT_EQ(ex->name(), GetParam());
  const Result r = ex->extract(scene.points);
  ASSERT_FALSE(r.lines.empty());
  EXPECT_GT(r.input_points, 0U);
  EXPECT_LE(r.input_points, scene.points.size());
  for (const auto& l : r.lines) {
    EXPECT_TRUE(std::isfinite(l.slope) && std::isfinite(l.intercept));
    EXPECT_LE(l.x_min, l.x_max);
    EXPECT_GE(l.support, p.min_model_points);
  }
}

INSTANTIATE_TEST_SUITE_P(Findlines, EachAlgorithm, ::testing::ValuesIn(algorithm_names()),
                         param_name);

TEST(OnePointVariants, ClusterTheInput) {
  const Scene scene = make_scene({1.5, 0.0, 0.0});
  for (const auto* name : {"rgop", "rgoppn", "rgoppni"}) {
    const Result r = make_line_extractor(name, {}, 1)->extract(scene.points);
    EXPECT_LT(r.input_points, scene.points.size() / 2) << name;
  }
  EXPECT_EQ(make_line_extractor("pearl", {}, 1)->extract(scene.points).input_points,
            scene.points.size());
}

TEST(PosNegSplit, NeverCrossesTheLaneWithTheSensorTurned) {
  // docs/design/findlines.md, section 6.2: the sensor turned 20 degrees to the left, so the row on
  // its left (positive intercept) reaches y < 0 at about 2.2 m. Seeding lines from "y >= 0" and "y
  // < 0" points would mix its far points with the right row's; the split along the rows must not,
  // and the left row must keep its far, y < 0, points.
  for (const auto* name : {"rgoppn", "rgoppni"}) {
    for (std::uint64_t seed : {1U, 2U, 3U, 4U}) {
      const Scene scene = make_scene({1.5, 0.0, 20.0, 0, 0.0, 0.0, seed});
      const TrueLine left = row_in_sensor(scene.row_y[3], scene.sensor);
      ASSERT_GT(left.intercept, 0.0);
      ASSERT_LT(left.slope * 3.5 + left.intercept, 0.0);
      auto ex = make_line_extractor(name, {}, seed);
      for (int call = 0; call < 3; ++call) {
        const Result r = ex->extract(scene.points);
        EXPECT_TRUE(finds_nearest_rows(r, scene)) << name << " seed " << seed;
        const TrueLine right = row_in_sensor(scene.row_y[2], scene.sensor);
        const auto side = [&](const engrais::geometry::Line& l, double x) {
          // Offset from the lane centre line, along the sensor's y.
          return l.y_at(x) - (left.slope * x + (left.intercept + right.intercept) / 2);
        };
        bool reaches_far = false;
        for (const auto& l : r.lines) {
          // A crossing model goes from one side of the lane to the other where it
          // has points.
          EXPECT_GT(side(l, l.x_min) * side(l, l.x_max), 0.0)
              << name << " seed " << seed << " call " << call << ": a=" << l.slope
              << " b=" << l.intercept << " n=" << l.support << " x " << l.x_min << ".." << l.x_max;
          reaches_far = reaches_far || (matches(l, left, 0.02, 1.0) && l.x_max > 2.5);
        }
        EXPECT_TRUE(reaches_far) << "the left row lost its y < 0 points: " << name << " seed "
                                 << seed << " call " << call;
      }
    }
  }
}

TEST(Factory, KnowsTheSixNamesAndListsThemForAnUnknownOne) {
  const auto names = algorithm_names();
  ASSERT_EQ(names.size(), pcl_ransac_available() ? 7U : 6U);
  for (const auto n : names) EXPECT_EQ(make_line_extractor(n)->name(), n);
  try {
    make_line_extractor("ransac");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("ransac"), std::string::npos);
    for (const auto n : names) EXPECT_NE(what.find(std::string(n)), std::string::npos) << what;
  }
}

TEST(Factory, ValidatesParamsNamingTheField) {
  Params p;
  p.outlier_distance = -1.0;
  try {
    make_line_extractor("rgop", p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("outlier_distance"), std::string::npos);
  }
  p = {};
  p.population_size = 100;  // rgoppni keeps one bit per line
  EXPECT_THROW(make_line_extractor("rgoppni", p), std::invalid_argument);
  p = {};
  p.neighbourhood_k = 17;  // the neighbourhood keeps at most 16 per point
  try {
    make_line_extractor("pearl", p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("neighbourhood_k"), std::string::npos);
  }
}

TEST(Ruby, RemembersTheLastCallsLinesUntilReset) {
  const Scene scene = make_scene({1.5, 0.0, 0.0});
  // One iteration of 12 candidates finds both nearest rows in a few calls out of a hundred, so
  // calls that keep finding them are refitting the lines the previous call left. Counted over
  // 40 seeds: once found, the rows are found again by each of the next five calls; after reset()
  // the next call is as blind as a first one.
  Params p;
  p.max_iterations = 1;
  p.population_size = 12;
  int found = 0, kept = 0, after_reset = 0, first_call = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    auto ex = make_line_extractor("rgop", p, seed);
    bool hit = false;
    for (int call = 0; call < 40 && !hit; ++call) {
      hit = finds_nearest_rows(ex->extract(scene.points), scene);
      first_call += hit && call == 0;
    }
    if (!hit) continue;
    ++found;
    bool all = true;
    for (int call = 0; call < 5; ++call)
      all = finds_nearest_rows(ex->extract(scene.points), scene) && all;
    kept += all;
    ex->reset();
    after_reset += static_cast<bool>(finds_nearest_rows(ex->extract(scene.points), scene));
  }
  EXPECT_GE(found, 36);
  EXPECT_GE(kept, found - 2) << "the rows found by one call are lost by the next ones";
  EXPECT_LE(after_reset, 6) << "reset() kept the lines";
  EXPECT_LE(first_call, 6) << "one call finds the rows too often to tell memory from luck";
}
