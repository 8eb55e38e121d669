#include "engrais/navigation/control_inputs.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_helpers.hpp"

namespace nav = engrais::navigation;

namespace {

TEST(ControlInputs, RatioUsesSignedDistances) {
  EXPECT_NEAR(*nav::lane_ratio(0.6, 0.6), 0.0, 1e-12);
  EXPECT_NEAR(*nav::lane_ratio(0.3, 0.9), 0.3 / 0.9 - 1.0, 1e-12);  // nearer the left row
  EXPECT_NEAR(*nav::lane_ratio(0.9, 0.3), 1.0 - 0.3 / 0.9, 1e-12);
  EXPECT_EQ(*nav::lane_ratio(-0.1, 1.3), -1.0);  // both rows on the right: beyond the left row
  EXPECT_EQ(*nav::lane_ratio(1.3, -0.1), 1.0);
  EXPECT_EQ(*nav::lane_ratio(0.0, 1.2), -1.0);  // on the left row; the original's 0/0 case
  EXPECT_FALSE(nav::lane_ratio(0.0, 0.0).has_value());
  EXPECT_FALSE(nav::lane_ratio(NAN, 0.5).has_value());
}

TEST(ControlInputs, AngleFromFoundLinesAndRatioFromCentrePair) {
  auto s = navtest::selection(navtest::rows(1.2, 0.15, 0.1), 1.2);
  const auto in = nav::compute_control_inputs(s);
  ASSERT_TRUE(in);
  EXPECT_NEAR(in->angle, 0.1, 1e-9);
  EXPECT_NEAR(in->ratio, 0.45 / 0.75 - 1.0, 1e-9);  // 0.15 m left of centre
  for (auto& l : s.lines) l.found = false;
  s.found_count = 0;
  EXPECT_FALSE(nav::compute_control_inputs(s).has_value());
}

TEST(ControlInputs, LaneCentreFromEveryFoundRow) {
  auto s = navtest::selection(navtest::rows(1.0, 0.04), 1.0);
  // Both lane rows missing (a hole): the outer rows still give the centre and the ratio.
  s.lines[1].found = s.lines[2].found = false;
  s.found_count = 2;
  ASSERT_TRUE(nav::lane_centre(s));
  EXPECT_NEAR(*nav::lane_centre(s), -0.04, 1e-9);
  const auto in = nav::compute_control_inputs(s);
  ASSERT_TRUE(in);
  EXPECT_NEAR(in->ratio, 0.46 / 0.54 - 1.0, 1e-9);
}

TEST(ControlInputs, ShortFarSegmentsWeighLess) {
  const auto through = navtest::line(0.0, 0.5, -4.0, 4.0, 40);  // both lidars, through the robot
  const auto far = navtest::line(0.0, 0.5, 3.5, 4.0, 4);        // a row end far ahead
  EXPECT_GT(nav::offset_weight(through), 50.0 * nav::offset_weight(far));
  EXPECT_GT(nav::slope_weight(through), 100.0 * nav::slope_weight(far));
  EXPECT_GT(nav::slope_weight(far), 0.0);
}

TEST(ControlInputs, RowsSeenOnlyAheadAreExtrapolatedWithTheCommonSlope) {
  // Before the rows: a lane row seen 2-4 m ahead, truly at +0.5 m and parallel to the robot
  // (slope 0), fitted 0.05 rad off. Its own slope carries that error back to the robot (0.15 m
  // from the segment's centre); the common slope of the rows in view carries less.
  const auto left = navtest::line(std::tan(0.05), 0.5 - 3.0 * std::tan(0.05), 2.0, 4.0, 20);
  EXPECT_NEAR(left.perpendicular_offset(), 0.35, 0.01);
  const double common = std::tan(0.0125);  // what the support weights give: 1 part in 4
  // Through the segment's centre (3 m, 0.5 m) with the common slope: 3 * 0.0125 m off.
  EXPECT_NEAR(nav::offset_with_slope(left, common), 0.5 - 3.0 * common, 1e-3);
  EXPECT_LT(std::abs(nav::offset_with_slope(left, common) - 0.5),
            0.3 * std::abs(left.perpendicular_offset() - 0.5));
  // A line through the robot keeps its own offset, whatever the slope given.
  const auto through = navtest::line(0.1, 0.4, -2.0, 2.0);
  EXPECT_DOUBLE_EQ(nav::offset_with_slope(through, 0.0), through.perpendicular_offset());
  // So does one without extent (a predicted line).
  EXPECT_DOUBLE_EQ(nav::offset_with_slope(navtest::line(0.1, 0.4, 0.0, 0.0), 0.0),
                   navtest::line(0.1, 0.4).perpendicular_offset());
}

}  // namespace
