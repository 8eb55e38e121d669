#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engrais/sim/scoring.hpp"

namespace es = engrais::sim;
using engrais::geometry::Pose2;

namespace {

// Two crop rows at y = -/+ 0.5 (one lane at y = 0) from x = 0 to 10, plus `extra` plants.
es::Field lane_field(std::vector<es::Plant> extra = {}) {
  es::Field f;
  for (int i = 0; i <= 10; ++i) {
    f.plants.push_back({double(i), -0.5, es::PlantKind::crop, 0.02});
    f.plants.push_back({double(i), 0.5, es::PlantKind::crop, 0.02});
  }
  for (const auto& p : extra) f.plants.push_back(p);
  f.layout.row_spacing = 1.0;
  f.layout.first_row_y = -0.5;
  f.layout.row_count = 2;
  f.layout.crop_x_min = 0.0;
  f.layout.crop_x_max = 10.0;
  return f;
}

}  // namespace

TEST(Scoring, CropUnderAWheelIsCrushedOnceAndOneJustOutsideIsNot) {
  // Left wheel strip: y in [0.2, 0.35]; its stem radius 0.02 overlaps when |y - edge| < 0.02.
  const es::Field f = lane_field({{5.0, 0.275, es::PlantKind::crop, 0.02},     // under the wheel
                                  {6.0, 0.371, es::PlantKind::crop, 0.02},     // 1 mm outside
                                  {6.5, 0.369, es::PlantKind::crop, 0.02},     // 1 mm inside
                                  {7.0, 0.0, es::PlantKind::crop, 0.02},       // between wheels
                                  {7.5, -0.275, es::PlantKind::weed, 0.02}});  // weeds don't count
  const es::PlantIndex index(f);
  es::Scorer scorer(f, index);
  // 1 m/s along y = 0, but only at 20 Hz: the scorer must fill the 5 cm gaps itself.
  for (int i = 0; i <= 200; ++i) scorer.update(i * 0.05, {i * 0.05, 0.0, 0.0});
  const auto s = scorer.score();
  ASSERT_EQ(s.crushed.size(), 2U);
  EXPECT_EQ(s.crushed[0].x, 5.0);
  EXPECT_NEAR(s.crushed[0].t, 5.0 - 0.22 - 0.02, 0.006);  // first touch by the strip's front
  EXPECT_EQ(s.crushed[1].x, 6.5);
  EXPECT_FALSE(s.success);
}

TEST(Scoring, TurningOnTheSpotSweepsTheWheels) {
  // A crop on the circle the wheel centres trace, 90 degrees away: a single 180-degree update
  // must still catch it.
  const es::Field f = lane_field({{3.0, 0.275 * 0.0 + 0.0, es::PlantKind::crop, 0.02}});
  es::Field g = f;
  g.plants.back() = {3.0 + 0.275, 0.0, es::PlantKind::crop, 0.02};
  const es::PlantIndex index(g);
  es::Scorer scorer(g, index);
  scorer.update(0.0, {3.0, 0.0, 0.0});
  scorer.update(1.0, {3.0, 0.0, std::numbers::pi / 2});
  ASSERT_EQ(scorer.crushed().size(), 1U);
  EXPECT_NEAR(scorer.crushed()[0].x, 3.275, 1e-12);
}

TEST(Scoring, LaneDrivenEndToEnd) {
  const es::Field f = lane_field();
  const es::PlantIndex index(f);
  {
    es::Scorer scorer(f, index);
    for (int i = 0; i <= 100; ++i) scorer.update(i, {0.5 + i * 0.09, 0.1, 0.0});  // 0.5 .. 9.5
    EXPECT_EQ(scorer.score().lanes_driven, std::vector<bool>{true});
    EXPECT_TRUE(scorer.score().success);
  }
  {
    es::Scorer scorer(f, index);
    for (int i = 0; i <= 100; ++i) scorer.update(i, {0.6 + i * 0.089, 0.1, 0.0});  // 0.6 .. 9.5
    EXPECT_EQ(scorer.score().lanes_driven, std::vector<bool>{false});
  }
  {
    // Leaving the lane half-way splits the pass: neither stint covers the lane.
    es::Scorer scorer(f, index);
    for (int i = 0; i <= 100; ++i) {
      const double x = i * 0.1;
      scorer.update(i, {x, (x > 4.0 && x < 5.0) ? 0.7 : 0.0, 0.0});
    }
    EXPECT_EQ(scorer.score().lanes_driven, std::vector<bool>{false});
  }
}

TEST(Scoring, MseAgainstTheNominalLaneCentre) {
  const es::Field f = lane_field();
  const es::PlantIndex index(f);
  es::Scorer scorer(f, index);
  // Square wave of +-0.1 m: samples inside [1, 9] give MSE 0.01 exactly; outside are ignored.
  int in_window = 0;
  for (int i = 0; i <= 1000; ++i) {
    const double x = i * 0.01;
    const double y = (x < 1.0 || x > 9.0) ? 0.4 : (i % 2 ? 0.1 : -0.1);
    in_window += (x >= 1.0 && x <= 9.0) ? 1 : 0;
    scorer.update(i * 0.01, {x, y, 0.0});
  }
  const auto s = scorer.score();
  EXPECT_EQ(s.mse_samples, static_cast<std::size_t>(in_window));
  EXPECT_NEAR(s.mse, 0.01, 1e-12);
}

TEST(Scoring, MseIsNanWithoutSamples) {
  const es::Field f = lane_field();
  const es::PlantIndex index(f);
  es::Scorer scorer(f, index);
  scorer.update(0, {0, 0, 0});
  EXPECT_TRUE(std::isnan(scorer.score().mse));
  EXPECT_EQ(scorer.score().mse_samples, 0U);
}
