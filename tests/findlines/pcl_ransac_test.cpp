// pcl-ransac beyond what every algorithm is tested for (extractors_test.cpp runs it through those
// tests too): rows among outliers, its seed, its parameters, and a build without PCL.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <tuple>

#include "engrais/findlines/line_extractor.hpp"
#include "engrais/findlines/pcl_ransac.hpp"
#include "scenes.hpp"

using namespace engrais::findlines;
using namespace engrais::findlines::testing;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// `rows` rows `spacing` apart centred on the sensor, which is turned by `yaw_deg`, and `outliers`
// weeds anywhere in the lanes (at least 0.15 m from a row).
Scene rows_with_outliers(int rows, double spacing, double yaw_deg, int outliers,
                         std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Scene scene;
  scene.sensor = {0.0, 0.0, yaw_deg * kDeg};
  const double first = -0.5 * (rows - 1) * spacing;
  scene.stems = make_rows(rows, spacing, first, -4.0, 4.0, 0.25, 0.01, rng);
  for (int k = 0; k < rows; ++k) scene.row_y.push_back(first + k * spacing);
  std::uniform_real_distribution<double> wx(-3.5, 3.5), lane(0.0, rows - 1.0);
  for (int w = 0; w < outliers; ++w) {
    const double u = lane(rng);
    const double offset =
        std::floor(u) + 0.15 / spacing + (u - std::floor(u)) * (1 - 0.3 / spacing);
    scene.stems.push_back({wx(rng), first + offset * spacing, 0.02, -1});
  }
  ScanSpec spec;
  spec.angle_min = -std::numbers::pi;  // all around: rows behind count too
  spec.angle_max = std::numbers::pi;
  spec.beams = 720;
  const auto scan = cast_scan(scene.stems, scene.sensor, spec, rng);
  scene.points = engrais::lidar_filter::scan_to_points(
      {scan.ranges, scan.angle_min, scan.angle_increment, scan.range_min, scan.range_max});
  return scene;
}

// How many of the scene's rows a line matches (intercept within 3 cm, angle within 1.5 deg).
std::size_t rows_found(const Result& r, const Scene& s) {
  std::size_t found = 0;
  for (const double y : s.row_y) {
    const TrueLine t = row_in_sensor(y, s.sensor);
    for (const auto& l : r.lines) {
      if (std::abs(l.intercept - t.intercept) <= 0.03 &&
          std::abs(std::atan(l.slope) - std::atan(t.slope)) <= 1.5 * kDeg) {
        ++found;
        break;
      }
    }
  }
  return found;
}

class PclRansac : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!pcl_ransac_available()) GTEST_SKIP() << "this build has no PCL";
  }
};

using Lines = std::vector<std::tuple<double, double, std::size_t>>;

Lines lines_of(const Result& r) {
  Lines out;
  for (const auto& l : r.lines) out.emplace_back(l.slope, l.intercept, l.support);
  return out;
}

}  // namespace

TEST_F(PclRansac, FindsTwoRowsAmongOutliers) {
  for (const std::uint64_t seed : {1U, 2U, 3U}) {
    const Scene scene = rows_with_outliers(2, 1.2, 6.0, 25, seed);
    const Result r = make_line_extractor("pcl-ransac", {}, seed)->extract(scene.points);
    EXPECT_EQ(rows_found(r, scene), 2U) << "seed " << seed;
  }
}

TEST_F(PclRansac, FindsFourRowsAmongOutliersRawOrClustered) {
  for (const bool clustered : {false, true}) {
    Params p;
    p.pcl_ransac.clustered = clustered;
    p.pcl_ransac.min_inliers = clustered ? 4 : 8;
    for (const std::uint64_t seed : {4U, 5U, 6U}) {
      const Scene scene = rows_with_outliers(4, 1.0, -12.0, 40, seed);
      const Result r = make_line_extractor("pcl-ransac", p, seed)->extract(scene.points);
      EXPECT_EQ(rows_found(r, scene), 4U) << "seed " << seed << " clustered " << clustered;
      if (clustered) {
        EXPECT_LT(r.input_points, scene.points.size() / 2);
      }
    }
  }
}

TEST_F(PclRansac, TheSameSeedGivesTheSameLinesAndTheSeedReachesPcl) {
  // Few hypotheses per line, so that the draws decide which lines come out: PCL's own models
  // seed their generator with 12345 whatever the caller wants, so without the extractor's seed
  // every seed would give the same lines.
  Params p;
  p.pcl_ransac.max_iterations = 3;
  const Scene scene = rows_with_outliers(4, 1.0, 3.0, 40, 7);
  std::set<Lines> distinct;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    auto a = make_line_extractor("pcl-ransac", p, seed);
    auto b = make_line_extractor("pcl-ransac", p, seed);
    for (int call = 0; call < 2; ++call) {
      const Result ra = a->extract(scene.points), rb = b->extract(scene.points);
      ASSERT_EQ(lines_of(ra), lines_of(rb)) << "seed " << seed << " call " << call;
      EXPECT_EQ(ra.energy, rb.energy);
      distinct.insert(lines_of(ra));
    }
  }
  EXPECT_GT(distinct.size(), 4U);
}

TEST_F(PclRansac, StopsAtMaxLinesAndAtMinInliers) {
  const Scene scene = rows_with_outliers(4, 1.0, 0.0, 0, 8);
  Params p;
  p.pcl_ransac.max_lines = 2;
  EXPECT_EQ(make_line_extractor("pcl-ransac", p, 1)->extract(scene.points).lines.size(), 2U);
  p = {};
  p.pcl_ransac.min_inliers = scene.points.size();  // no line holds every point
  const Result r = make_line_extractor("pcl-ransac", p, 1)->extract(scene.points);
  EXPECT_TRUE(r.lines.empty());
  EXPECT_DOUBLE_EQ(r.energy, static_cast<double>(scene.points.size()) * p.outlier_penalty);
}

TEST_F(PclRansac, RejectsBadParamsNamingTheField) {
  const auto error_of = [](const PclRansacParams& bad) {
    Params p;
    p.pcl_ransac = bad;
    try {
      make_line_extractor("pcl-ransac", p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  PclRansacParams bad;
  bad.distance_threshold = 0.0;
  EXPECT_NE(error_of(bad).find("distance_threshold"), std::string::npos) << error_of(bad);
  bad = {};
  bad.distance_threshold = std::nan("");
  EXPECT_NE(error_of(bad).find("distance_threshold"), std::string::npos) << error_of(bad);
  bad = {};
  bad.max_iterations = 0;
  EXPECT_NE(error_of(bad).find("max_iterations"), std::string::npos) << error_of(bad);
  bad = {};
  bad.min_inliers = 2;
  EXPECT_NE(error_of(bad).find("min_inliers"), std::string::npos) << error_of(bad);
  bad = {};
  bad.max_lines = 0;
  EXPECT_NE(error_of(bad).find("max_lines"), std::string::npos) << error_of(bad);
  // The shared fields it uses are checked too.
  Params p;
  p.stem_radius = -0.01;
  EXPECT_THROW(make_line_extractor("pcl-ransac", p), std::invalid_argument);
}

TEST(PclRansacAvailability, ListedExactlyWhenBuiltAndOtherwiseRefusedWithTheReason) {
  const auto names = algorithm_names();
  const bool listed = std::find(names.begin(), names.end(), "pcl-ransac") != names.end();
  EXPECT_EQ(listed, pcl_ransac_available());
  if (pcl_ransac_available()) {
    EXPECT_EQ(make_line_extractor("pcl-ransac")->name(), "pcl-ransac");
  } else {
    try {
      make_line_extractor("pcl-ransac");
      FAIL();
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("PCL"), std::string::npos) << e.what();
    }
  }
}
