#include "engrais/navigation/lane_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace nav = engrais::navigation;

namespace {

TEST(LaneFilter, StartsFromTheFirstMeasurementThenLowPasses) {
  nav::LaneFilter f;
  EXPECT_FALSE(f.update(std::nullopt, 0.0).has_value());
  auto e = f.update(0.02, 0.01);
  ASSERT_TRUE(e);
  EXPECT_DOUBLE_EQ(e->centre, 0.02);
  e = f.update(0.06, 0.01);  // within the gate: moves by the gain only
  EXPECT_NEAR(e->centre, 0.02 + f.params().offset_gain * 0.04, 1e-12);
}

TEST(LaneFilter, PredictsFromTheCommand) {
  nav::LaneFilter f;
  f.update(0.0, 0.1);
  // 0.2 m/s straight for 1 s with the rows at 0.1 rad: the lane centre moves 0.2 sin(0.1) left.
  f.predict({0.2, 0.2}, 1.0);
  EXPECT_NEAR(f.estimate()->centre, 0.2 * std::sin(0.1), 1e-12);
  EXPECT_NEAR(f.estimate()->angle, 0.1, 1e-12);
  // A spin on the spot turns the rows the other way and leaves the centre where it is.
  const double c = f.estimate()->centre;
  f.predict({-0.055, 0.055}, 1.0);  // 0.2 rad/s counter-clockwise
  EXPECT_NEAR(f.estimate()->centre, c, 1e-12);
  EXPECT_NEAR(f.estimate()->angle, 0.1 - 0.2, 1e-12);
}

TEST(LaneFilter, GatesOutliersAndRestartsWhenTheyPersist) {
  nav::LaneFilterParams p;
  p.max_rejects = 2;
  nav::LaneFilter f(p);
  f.update(0.0, 0.0);
  // A weed line taken for a row: 0.2 m off, ignored.
  EXPECT_DOUBLE_EQ(f.update(0.2, 0.0)->centre, 0.0);
  EXPECT_DOUBLE_EQ(f.update(0.2, 0.0)->centre, 0.0);
  EXPECT_EQ(f.rejects(), 2);
  // The third in a row: the prediction is what is wrong.
  EXPECT_DOUBLE_EQ(f.update(0.2, 0.0)->centre, 0.2);
  EXPECT_EQ(f.rejects(), 0);
}

TEST(LaneFilter, WeakMeasurementsDoNotRestartIt) {
  // ruby on engrais4 seed 4, lane 2 near x = 24 m: the row ends ahead, a short segment behind the
  // robot joined to a weed gave a lane 0.07 m right and 0.15 rad off, with a few percent of the
  // usual information, for more than max_rejects periods; restarting on it crushed a crop.
  nav::LaneFilterParams p;
  p.max_rejects = 2;
  nav::LaneFilter f(p);
  for (int i = 0; i < 5; ++i) f.update(0.0, 0.0, 250.0);
  for (int i = 0; i < 10; ++i) {
    const auto e = f.update(-0.11, -0.15, 10.0);
    EXPECT_DOUBLE_EQ(e->centre, 0.0);
    EXPECT_DOUBLE_EQ(e->angle, 0.0);
  }
  // Measurements as informative as the accepted ones still restart it.
  f.update(-0.11, -0.15, 200.0);
  f.update(-0.11, -0.15, 200.0);
  EXPECT_DOUBLE_EQ(f.update(-0.11, -0.15, 200.0)->centre, -0.11);
  // With the rule disabled the weak ones restart it too.
  p.restart_min_information = 0.0;
  nav::LaneFilter g(p);
  for (int i = 0; i < 5; ++i) g.update(0.0, 0.0, 250.0);
  for (int i = 0; i < 3; ++i) g.update(-0.11, -0.15, 10.0);
  EXPECT_DOUBLE_EQ(g.estimate()->centre, -0.11);
}

TEST(LaneFilter, DisabledPassesMeasurementsThrough) {
  nav::LaneFilterParams p;
  p.enabled = false;
  nav::LaneFilter f(p);
  f.update(0.0, 0.0);
  EXPECT_DOUBLE_EQ(f.update(0.3, 0.2)->centre, 0.3);
  EXPECT_FALSE(f.update(std::nullopt, 0.2).has_value());
}

TEST(LaneFilter, RejectsBadParameters) {
  nav::LaneFilterParams p;
  p.offset_gain = 0.0;
  EXPECT_THROW(nav::LaneFilter{p}, std::invalid_argument);
}

}  // namespace
