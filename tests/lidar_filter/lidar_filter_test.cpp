#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "engrais/lidar_filter/lidar_filter.hpp"

namespace lf = engrais::lidar_filter;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Beams every 90 degrees from -90: right, ahead, left.
lf::ScanView three_beams(const std::vector<float>& ranges) {
  return {ranges, -std::numbers::pi / 2, std::numbers::pi / 2, 0.1, 4.0};
}

}  // namespace

TEST(LidarFilterScan, ConvertsBeamsToPointsAtTheirAngles) {
  const std::vector<float> ranges{1.0F, 2.0F, 3.0F};
  const auto pts = lf::scan_to_points(three_beams(ranges));
  ASSERT_EQ(pts.size(), 3U);
  EXPECT_NEAR(pts[0].x, 0.0, 1e-9);
  EXPECT_NEAR(pts[0].y, -1.0, 1e-9);
  EXPECT_NEAR(pts[1].x, 2.0, 1e-9);
  EXPECT_NEAR(pts[1].y, 0.0, 1e-9);
  EXPECT_NEAR(pts[2].y, 3.0, 1e-9);
  EXPECT_EQ(pts[2].weight, 1.0);
}

TEST(LidarFilterScan, DropsNanInfiniteAndOutOfRangeReturns) {
  const std::vector<float> ranges{kNaN, kInf, -kInf, 0.05F, 4.5F, 0.1F, 4.0F, 1.0F};
  const lf::ScanView scan{ranges, 0.0, 0.01, 0.1, 4.0};
  const auto pts = lf::scan_to_points(scan);
  ASSERT_EQ(pts.size(), 3U);  // 0.1 and 4.0 are inside the closed interval
  EXPECT_NEAR(std::hypot(pts[0].x, pts[0].y), 0.1, 1e-6);
  EXPECT_NEAR(std::hypot(pts[1].x, pts[1].y), 4.0, 1e-6);
}

TEST(LidarFilterScan, EmptyAndAllInvalidScansGiveNoPoints) {
  EXPECT_TRUE(lf::scan_to_points(three_beams({})).empty());
  EXPECT_TRUE(lf::scan_to_points(three_beams({kNaN, kInf, kNaN})).empty());
}

TEST(LidarFilterScan, RejectsInconsistentScanFields) {
  const std::vector<float> ranges{1.0F};
  EXPECT_THROW(lf::scan_to_points({ranges, 0.0, 0.01, 5.0, 4.0}), std::invalid_argument);
  EXPECT_THROW(lf::scan_to_points({ranges, std::nan(""), 0.01, 0.1, 4.0}), std::invalid_argument);
}

TEST(LidarFilterConfig, InvertedIntervalIsAnErrorNamingIt) {
  for (const char* name : {"x", "y", "r"}) {
    lf::Config cfg;
    lf::Interval bad{2.0, 1.0};
    if (name[0] == 'x') cfg.x = bad;
    if (name[0] == 'y') cfg.y = bad;
    if (name[0] == 'r') cfg.r = bad;
    try {
      lf::LidarFilter filter(cfg);
      FAIL() << "no exception for " << name;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + name + "'"), std::string::npos)
          << e.what();
    }
  }
  lf::Config nan_bound;
  nan_bound.r.min = std::nan("");
  EXPECT_THROW(lf::LidarFilter{nan_bound}, std::invalid_argument);
}

TEST(LidarFilterAreas, DefaultKeepsTheWholePlane) {
  for (const auto comb : {lf::Combination::kUnion, lf::Combination::kIntersection}) {
    lf::Config cfg;
    cfg.combination = comb;
    const lf::LidarFilter f(cfg);
    EXPECT_TRUE(f.keeps({1e6, -1e6, 1.0}));
    EXPECT_TRUE(f.keeps({0.0, 0.0, 1.0}));
  }
}

TEST(LidarFilterAreas, BoxOnly) {
  lf::Config cfg;
  cfg.x = {0.0, 2.0};
  cfg.y = {-1.0, 1.0};
  const lf::LidarFilter f(cfg);  // annulus unbounded, intersection: the box alone decides
  EXPECT_TRUE(f.keeps({1.0, 0.5, 1.0}));
  EXPECT_TRUE(f.keeps({0.0, -1.0, 1.0}));  // closed
  EXPECT_FALSE(f.keeps({-0.1, 0.0, 1.0}));
  EXPECT_FALSE(f.keeps({1.0, 1.5, 1.0}));
}

TEST(LidarFilterAreas, AnnulusOnly) {
  lf::Config cfg;
  cfg.r = {0.5, 2.0};
  const lf::LidarFilter f(cfg);
  EXPECT_FALSE(f.keeps({0.3, 0.0, 1.0}));
  EXPECT_TRUE(f.keeps({0.0, -1.0, 1.0}));
  EXPECT_TRUE(f.keeps({-1.2, 1.2, 1.0}));
  EXPECT_FALSE(f.keeps({2.0, 1.0, 1.0}));
}

TEST(LidarFilterAreas, UnionKeepsEitherArea) {
  lf::Config cfg;
  cfg.x = {0.0, 1.0};
  cfg.y = {0.0, 1.0};
  cfg.r = {3.0, 4.0};
  cfg.combination = lf::Combination::kUnion;
  const lf::LidarFilter f(cfg);
  EXPECT_TRUE(f.keeps({0.5, 0.5, 1.0}));   // box only
  EXPECT_TRUE(f.keeps({-3.5, 0.0, 1.0}));  // annulus only
  EXPECT_FALSE(f.keeps({2.0, 0.0, 1.0}));  // neither
}

TEST(LidarFilterAreas, IntersectionNeedsBoth) {
  lf::Config cfg;
  cfg.x = {0.0, lf::kUnbounded};  // half-plane ahead: one end unbounded
  cfg.r = {0.5, 2.0};
  const lf::LidarFilter f(cfg);
  EXPECT_TRUE(f.keeps({1.0, 0.5, 1.0}));
  EXPECT_FALSE(f.keeps({-1.0, 0.5, 1.0}));  // annulus but behind
  EXPECT_FALSE(f.keeps({3.0, 0.0, 1.0}));   // ahead but too far
  EXPECT_FALSE(f.keeps({0.1, 0.1, 1.0}));   // ahead but too close
}

TEST(LidarFilterAreas, FiltersAScanAndReusesTheOutput) {
  lf::Config cfg;
  cfg.y = {-lf::kUnbounded, 0.5};  // drops the left beam only
  const lf::LidarFilter f(cfg);
  const std::vector<float> ranges{1.0F, 2.0F, 3.0F, kNaN};
  engrais::geometry::PointSet out(10);
  f.filter(three_beams(ranges), out);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_NEAR(out[1].x, 2.0, 1e-9);
  EXPECT_EQ(f.filter(std::span<const engrais::geometry::Point2>(out)).size(), 2U);
}
