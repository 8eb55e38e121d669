#include "engrais/navigation/selector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_helpers.hpp"

namespace nav = engrais::navigation;
using navtest::line;
using navtest::rows;

namespace {

nav::Selector initialised(double d = 1.2) {
  nav::Selector s;
  for (int i = 0; i < 10; ++i) s.update(rows(d));
  EXPECT_EQ(s.selection().status, nav::TrackStatus::Tracking);
  return s;
}

TEST(Selector, InitialisesOverTenSamples) {
  nav::Selector s;
  for (int i = 0; i < 9; ++i) {
    // Spacing 1.2, except two periods where a weed line 0.35 m right of the robot passes for
    // the nearest right row (spacing 0.95); a lone line or a same-side pair is no sample.
    if (i == 2 || i == 5)
      s.update({line(0.0, 0.6), line(0.0, -0.35, -3.0, 3.0, 8), line(0.0, -0.6, -3.0, 3.0, 10)});
    else
      s.update(rows(1.2));
    s.update({line(0.0, 0.6)});
    s.update({line(0.0, 0.6), line(0.0, 1.8)});
    EXPECT_EQ(s.selection().status, nav::TrackStatus::Initialising);
    EXPECT_EQ(s.selection().init_samples, static_cast<std::size_t>(i + 1));
  }
  const auto& sel = s.update(rows(1.2));
  ASSERT_EQ(sel.status, nav::TrackStatus::Tracking);
  // The median spacing: the two wrong periods do not bend it (a mean would give 1.15).
  EXPECT_NEAR(sel.row_spacing, 1.2, 1e-9);
  ASSERT_EQ(sel.lines.size(), 4u);
  EXPECT_GT(sel.lines[1].line.intercept, 0.0);  // closest left
  EXPECT_LT(sel.lines[2].line.intercept, 0.0);  // closest right
  EXPECT_NEAR(sel.lines[0].line.intercept - sel.lines[1].line.intercept, sel.row_spacing, 1e-9);
}

TEST(Selector, InitialisationIgnoresSparseLinesNearTheRobot) {
  // rgoppni on engrais2 seed 14: besides the two lane rows (~250 points each, +0.47 and
  // -0.50 m) the finder returned a 4-6 point line 0.2 m right of the robot. As the closest pair
  // it made the spacing 0.67 m instead of 0.97 m, which tracking could never correct.
  nav::Selector s;
  for (int i = 0; i < 10; ++i)
    s.update({navtest::line(0.0, 0.47, 0.5, 4.0, 220), navtest::line(0.0, -0.5, 0.5, 4.0, 250),
              navtest::line(0.0, 1.5, 0.5, 4.0, 130), navtest::line(-0.07, -0.2, 2.7, 4.0, 6)});
  const auto& sel = s.selection();
  ASSERT_EQ(sel.status, nav::TrackStatus::Tracking);
  EXPECT_NEAR(sel.row_spacing, 0.97, 1e-9);
  EXPECT_NEAR(sel.lines[2].line.intercept, -0.5, 1e-12);
  // Support is compared per side: a row with a quarter of the other side's points still counts
  // (weeds thin rows of engrais4, a row seen by both lidars has twice the points).
  nav::Selector t;
  for (int i = 0; i < 10; ++i)
    t.update({navtest::line(0.0, 0.5, 0.5, 4.0, 100), navtest::line(0.0, -0.5, 0.5, 4.0, 430)});
  EXPECT_EQ(t.selection().status, nav::TrackStatus::Tracking);
  EXPECT_NEAR(t.selection().row_spacing, 1.0, 1e-9);
}

TEST(Selector, SelectsLeftToRightAndFollowsMotion) {
  auto s = initialised();
  const auto& sel = s.update(rows(1.2, 0.1, 0.05));
  EXPECT_EQ(sel.found_count, 4u);
  for (std::size_t i = 0; i + 1 < sel.lines.size(); ++i)
    EXPECT_GT(sel.lines[i].line.intercept, sel.lines[i + 1].line.intercept);
  EXPECT_NEAR(sel.lines[1].line.perpendicular_offset(), 0.6 - 0.1, 1e-9);
}

TEST(Selector, PredictsMissingLineFromSpacing) {
  auto s = initialised();
  auto seen = rows(1.2, 0.05, 0.02);
  seen.erase(seen.begin());  // leftmost row not seen
  const auto& sel = s.update(seen);
  EXPECT_EQ(sel.found_count, 3u);
  EXPECT_FALSE(sel.lines[0].found);
  EXPECT_TRUE(sel.lines[0].line.predicted);
  // Anchored on this cycle's slot 1, one spacing further left.
  EXPECT_NEAR(sel.lines[0].line.perpendicular_offset(),
              sel.lines[1].line.perpendicular_offset() + 1.2, 1e-6);
}

TEST(Selector, ClosestMatchWinsAndLineFillsOneSlot) {
  auto s = initialised();
  // Two candidates near slot 1 (b = 0.6): the closer must win; neither may fill slot 2.
  const auto& sel = s.update({line(0.0, 0.75), line(0.0, 0.62)});
  EXPECT_NEAR(sel.lines[1].line.intercept, 0.62, 1e-12);
  EXPECT_EQ(sel.found_count, 1u);
  EXPECT_TRUE(sel.lines[2].line.predicted);
}

TEST(Selector, EmptyCycleDoesNotLoseTrack) {
  auto s = initialised();
  auto& sel = s.update({});
  EXPECT_EQ(sel.status, nav::TrackStatus::Tracking);
  EXPECT_EQ(sel.found_count, 0u);
  EXPECT_NEAR(sel.lines[1].line.intercept, 0.6, 1e-9);  // last selection kept
  EXPECT_EQ(s.update(rows(1.2, 0.02)).found_count, 4u);
  // Beyond hold_cycles it reports lost, and still recovers when the rows come back.
  for (std::size_t i = 0; i <= s.params().hold_cycles; ++i) s.update({});
  EXPECT_EQ(s.selection().status, nav::TrackStatus::Lost);
  EXPECT_EQ(s.update(rows(1.2, 0.03)).status, nav::TrackStatus::Tracking);
}

TEST(Selector, OdometryCarriesTheRowsThroughAGap) {
  auto s = initialised();
  // 3 m without any line while the robot drives 0.05 m per period and turns 0.002 rad left:
  // the held rows move with it, and the lines seen afterwards from the new pose match them.
  const nav::Motion step{0.05, 0.0, 0.002, 0.05, true};
  double yaw = 0.0;
  for (int i = 0; i < 60; ++i) {
    s.update({}, step);
    yaw += 0.002;
    EXPECT_NE(s.selection().status, nav::TrackStatus::Lost) << i;
  }
  // The rows now run at -0.6 rad in the robot frame; the robot's lateral drift over the arc:
  const double r = 0.05 / 0.002;  // a 25 m radius
  const double lateral = r * (1.0 - std::cos(yaw));
  const auto after = rows(1.2, lateral, -yaw);
  EXPECT_NEAR(s.selection().lines[1].line.slope, std::tan(-yaw), 1e-3);
  EXPECT_NEAR(s.selection().lines[1].line.perpendicular_offset(), 0.6 - lateral, 0.01);
  EXPECT_EQ(s.update(after, {0, 0, 0, 0, true}).found_count, 4u);
  // Beyond hold_distance without a match it reports lost.
  for (int i = 0; i * 0.05 <= s.params().hold_distance; ++i) s.update({}, {0.05, 0, 0, 0.05, true});
  EXPECT_EQ(s.selection().status, nav::TrackStatus::Lost);
}

TEST(Selector, ShiftLanesReindexes) {
  auto s = initialised();
  s.shift_lanes(+1);  // robot moved one lane toward +y
  const auto& sel = s.selection();
  EXPECT_NEAR(sel.lines[2].line.intercept, 0.6, 1e-9);  // old closest left is now right
  EXPECT_NEAR(sel.lines[3].line.intercept, -0.6, 1e-9);
  EXPECT_NEAR(sel.lines[0].line.intercept, 3.0, 1e-9);  // new, predicted
  EXPECT_TRUE(sel.lines[0].line.predicted);
  EXPECT_THROW(s.shift_lanes(4), std::invalid_argument);
}

TEST(Selector, DropsALineThatDisagreesWithTheOtherRows) {
  auto s = initialised();
  auto seen = rows(1.2, 0.02);
  seen[1].intercept += 0.25;  // a weed line near the left row, e.g. through a hole of it
  seen[1].support = 5;
  const auto& sel = s.update(seen);
  EXPECT_EQ(sel.found_count, 3u);
  EXPECT_FALSE(sel.lines[1].found);
  EXPECT_TRUE(sel.lines[1].line.predicted);
  EXPECT_NEAR(sel.lines[1].line.perpendicular_offset(), 0.6 - 0.02, 1e-6);  // from the others
}

TEST(Selector, PredictsBothLaneRowsFromTheOuterRows) {
  auto s = initialised();
  auto seen = rows(1.2, -0.05);
  seen.erase(seen.begin() + 1, seen.begin() + 3);  // both lane rows in a hole (engrais4)
  const auto& sel = s.update(seen);
  EXPECT_EQ(sel.found_count, 2u);
  EXPECT_NEAR(sel.lines[1].line.perpendicular_offset(), 0.6 + 0.05, 1e-6);
  EXPECT_NEAR(sel.lines[2].line.perpendicular_offset(), -0.6 + 0.05, 1e-6);
}

TEST(Selector, RefinesTheRowSpacingWhileTracking) {
  auto s = initialised(1.2);  // the initialisation saw 1.2 m
  for (int i = 0; i < 400; ++i) s.update(rows(1.1));
  EXPECT_NEAR(s.selection().row_spacing, 1.1, 0.01);
  // A spacing beyond the gate (a mis-indexed row) does not move it.
  const double d = s.selection().row_spacing;
  s.update({line(0.0, 0.55), line(0.0, -1.2)});
  EXPECT_DOUBLE_EQ(s.selection().row_spacing, d);
  nav::SelectorParams p;
  p.refine_spacing = false;
  nav::Selector fixed(p);
  for (int i = 0; i < 10; ++i) fixed.update(rows(1.2));
  for (int i = 0; i < 50; ++i) fixed.update(rows(1.1));
  EXPECT_NEAR(fixed.selection().row_spacing, 1.2, 1e-9);
}

TEST(Selector, RefinesTheSpacingFromTheRowsWhereTheyAreSeenNotTheirExtrapolations) {
  // Rows 1.0 m apart seen only 2-4 m ahead (before the first plants, or at a row end), each fit
  // with a slope a few hundredths of a radian off, the outer ones one way and the inner ones the
  // other: extrapolated to the robot along their own slopes they fit a spacing of 1.04 m (1.03
  // learnt).
  const double xc = 3.0;
  const auto seen = [&](double slope, double y) {
    return line(slope, y - slope * xc, 2.0, 4.0, 30);
  };
  const engrais::geometry::LineList far_rows{seen(-0.03, 1.5), seen(0.03, 0.5), seen(-0.03, -0.5),
                                             seen(0.03, -1.5)};
  auto s = initialised(1.0);
  for (int i = 0; i < 200; ++i) s.update(far_rows);
  EXPECT_NEAR(s.selection().row_spacing, 1.0, 0.01);
}

TEST(Selector, ALoneLineThatMovesTheLaneByHalfASpacingIsHeldOff) {
  auto s = initialised();
  // A row-end stub while spinning: one short line 0.55 m from where slot 0's row is.
  auto stub = line(0.0, 1.8 + 0.35, 3.5, 4.0, 4);
  const auto& sel = s.update({stub});
  EXPECT_EQ(sel.found_count, 0u);
  EXPECT_EQ(sel.status, nav::TrackStatus::Tracking);
  EXPECT_NEAR(sel.lines[1].line.intercept, 0.6, 1e-9);  // held where it was
  // The real rows a few centimetres on are accepted again.
  EXPECT_EQ(s.update(rows(1.2, 0.03)).found_count, 4u);
  // Rows that really are elsewhere (after a long blind spell) are re-locked on.
  const auto far = rows(1.2, 0.3);
  for (std::size_t i = 0; i < s.params().jump_relock_cycles; ++i)
    EXPECT_EQ(s.update(far).found_count, 0u);
  EXPECT_EQ(s.update(far).found_count, 4u);
}

TEST(Selector, InitialisesFromBeforeTheRowsOnTheRowsNotTheirExtrapolations) {
  // 2.4 m before the first plants and turned 0.14 rad: the lane rows (1 m apart, at +0.52 and
  // -0.49 m) are seen only 2.3-4.2 m ahead, and findlines fitted the left one twice with
  // slopes 0.2 rad apart. Judged at the robot, one of those fits and the right row look like a
  // lane 0.66 m wide; judged where the plants are, the lane is about 1 m wide.
  const double a = std::tan(0.143), xc = 3.25;
  const auto through = [&](double slope, double y) { return y - slope * xc; };
  const double yl = a * xc + 0.52, yr = a * xc - 0.49;
  const engrais::geometry::LineList seen{line(0.057, through(0.057, yl), 2.3, 4.2, 20),
                                         line(0.218, through(0.218, yl), 2.3, 4.2, 18),
                                         line(0.113, through(0.113, yr), 2.3, 4.2, 35)};
  nav::Selector s;
  for (int i = 0; i < 10; ++i) s.update(seen);
  ASSERT_EQ(s.selection().status, nav::TrackStatus::Tracking) << s.init_note();
  EXPECT_NEAR(s.selection().row_spacing, 1.0, 0.12);
}

namespace {

// The period's points of plants at (x, y), each returned by several scans with a little noise.
engrais::geometry::PointSet returns_of(const std::vector<std::pair<double, double>>& plants,
                                       unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.01);
  engrais::geometry::PointSet out;
  for (const auto& [x, y] : plants)
    for (int scan = 0; scan < 8; ++scan) out.push_back({x + noise(rng), y + noise(rng), 1.0});
  return out;
}

}  // namespace

TEST(Selector, ARowAndAWeedLineCloserThanTheRobotIsWideAreNoLane) {
  // The robot 0.24 m left of its lane's centre on rows 1.11 m apart, before a line of weeds
  // along the lane's middle: the left row at +0.32 m, the weeds at -0.29 m (near the lidar,
  // as many returns as a row), the right row at -0.79 m. The robot is 0.70 m wide over its
  // wheels: a 0.61 m lane is not one it can drive, the lane is the rows either side.
  const engrais::geometry::LineList seen{line(0.0, 0.32, 1.0, 4.0, 20),
                                         line(0.0, -0.29, 0.3, 2.5, 18),
                                         line(0.0, -0.79, 1.0, 4.0, 16)};
  nav::Selector s;
  for (int i = 0; i < 10; ++i) s.update(seen);
  ASSERT_EQ(s.selection().status, nav::TrackStatus::Tracking);
  EXPECT_NEAR(s.selection().row_spacing, 1.11, 1e-9);
  EXPECT_NEAR(s.selection().lines[2].line.intercept, -0.79, 1e-12);
  // A bound below the robot's width takes the nearer pair, and the robot follows a lane centre
  // 0.25 m off, its left wheel on the row.
  nav::SelectorParams narrow;
  narrow.min_row_spacing = 0.3;
  nav::Selector t(narrow);
  for (int i = 0; i < 10; ++i) t.update(seen);
  ASSERT_EQ(t.selection().status, nav::TrackStatus::Tracking);
  EXPECT_NEAR(t.selection().row_spacing, 0.61, 1e-9);
}

TEST(Selector, APairWithARowBetweenItsLinesIsNoLane) {
  // 2.8 m before rows 1.07 m apart (at -0.5, 0.57 and 1.64 m), the first plants in view: the
  // right row is fitted, the left one (its plants start later) is not, and four weeds beyond it
  // line up 1.6 m left of the right row. That pair is a plausible spacing apart, but the left
  // row's plants stand between its lines.
  std::vector<std::pair<double, double>> plants;
  for (double x = 2.8; x <= 4.3; x += 0.32)
    plants.emplace_back(x, -0.5), plants.emplace_back(x, 1.64);
  for (double x = 3.4; x <= 4.3; x += 0.32) plants.emplace_back(x, 0.57);
  for (const double x : {1.7, 2.3, 2.9, 3.5}) plants.emplace_back(x, 1.1);
  const engrais::geometry::LineList seen{line(0.0, -0.5, 2.8, 4.3, 5), line(0.0, 1.1, 1.7, 3.5, 4)};
  const auto points = returns_of(plants, 3);
  nav::Selector checked;
  for (int i = 0; i < 10; ++i) checked.update(seen, {}, points);
  EXPECT_EQ(checked.selection().status, nav::TrackStatus::Initialising);
  EXPECT_NE(checked.init_note().find("1 with a row between them"), std::string::npos)
      << checked.init_note();
  // Without the check the robot takes it for its lane, and enters along the left row.
  nav::SelectorParams unchecked_params;
  unchecked_params.init_interior_ratio = 0.0;
  nav::Selector unchecked(unchecked_params);
  for (int i = 0; i < 10; ++i) unchecked.update(seen, {}, points);
  ASSERT_EQ(unchecked.selection().status, nav::TrackStatus::Tracking);
  EXPECT_NEAR(unchecked.selection().row_spacing, 1.6, 0.05);
}

TEST(Selector, WeedsInLineWhereOnlyOneOfItsRowsRunsAreNoRowBetweenThem) {
  // A robot in its lane, its left row starting 1.5 m ahead (ragged starts), its right row
  // running past it, and three weeds in line 0.15 m left of its centre, behind it.
  const auto field = [](std::initializer_list<double> weeds_x) {
    std::vector<std::pair<double, double>> plants;
    for (double x = -3.0; x <= 4.5; x += 0.85) plants.emplace_back(x, -0.68);
    for (double x = 1.5; x <= 4.5; x += 0.85) plants.emplace_back(x, 0.68);
    for (const double x : weeds_x) plants.emplace_back(x, 0.15);
    return returns_of(plants, 3);
  };
  const engrais::geometry::LineList seen{line(0.0, -0.68, -3.0, 4.2, 9),
                                         line(0.0, 0.68, 1.5, 4.05, 4)};
  nav::Selector behind;
  const auto weeds_behind = field({-2.8, -1.9, -1.0});
  for (int i = 0; i < 10; ++i) behind.update(seen, {}, weeds_behind);
  ASSERT_EQ(behind.selection().status, nav::TrackStatus::Tracking) << behind.init_note();
  EXPECT_NEAR(behind.selection().row_spacing, 1.36, 0.01);
  // The same weeds beside both rows are a row between them.
  nav::Selector beside;
  const auto weeds_beside = field({2.0, 2.9, 3.8});
  for (int i = 0; i < 10; ++i) beside.update(seen, {}, weeds_beside);
  EXPECT_EQ(beside.selection().status, nav::TrackStatus::Initialising);
  EXPECT_NE(beside.init_note().find("1 with a row between them"), std::string::npos)
      << beside.init_note();
}

TEST(Selector, TwoWeedsInLineInsideALaneAreNoRowBetweenItsLines) {
  // Standing in a lane 1.56 m wide, rows at 0.62 and -0.94 m with a plant every 0.7 m (one
  // return each), and two weeds 1.5 m apart in line between them, near the lidar, whose many
  // returns spread over several cells each: two plants are no row.
  engrais::geometry::PointSet points;
  for (double x = 0.3; x <= 3.8; x += 0.7) {
    points.push_back({x, 0.62, 1.0});
    points.push_back({x, -0.94, 1.0});
  }
  for (const double x : {0.9, 2.4})
    for (const double dx : {-0.05, 0.0, 0.05})
      for (const double dy : {-0.05, 0.0, 0.05}) points.push_back({x + dx, -0.33 + dy, 1.0});
  const engrais::geometry::LineList seen{line(0.0, 0.62, 0.3, 3.8, 6),
                                         line(0.0, -0.94, 0.3, 3.8, 6)};
  nav::Selector s;
  for (int i = 0; i < 10; ++i) s.update(seen, {}, points);
  ASSERT_EQ(s.selection().status, nav::TrackStatus::Tracking) << s.init_note();
  EXPECT_NEAR(s.selection().row_spacing, 1.56, 1e-9);
  // Counted as cells alone, as before, they were a row.
  nav::SelectorParams cells;
  cells.init_interior_min_plants = 0;
  nav::Selector t(cells);
  for (int i = 0; i < 10; ++i) t.update(seen, {}, points);
  EXPECT_EQ(t.selection().status, nav::TrackStatus::Initialising) << t.init_note();
}

TEST(Selector, WeedsInsideALaneDoNotHideIt) {
  // Sparse rows (a plant every 0.6 m, 3 m in view ahead) 1.0 m apart with 12 weeds scattered
  // in the lane: the lane is found on every draw.
  for (unsigned seed = 1; seed <= 30; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> along(1.0, 4.0), across(-0.4, 0.4);
    std::vector<std::pair<double, double>> plants;
    for (double x = 1.0; x <= 4.0; x += 0.6)
      plants.emplace_back(x, 0.5), plants.emplace_back(x, -0.5);
    for (int w = 0; w < 12; ++w) plants.emplace_back(along(rng), across(rng));
    const engrais::geometry::LineList seen{line(0.0, 0.5, 1.0, 4.0, 6),
                                           line(0.0, -0.5, 1.0, 4.0, 6)};
    nav::Selector s;
    const auto points = returns_of(plants, seed);
    for (int i = 0; i < 10; ++i) s.update(seen, {}, points);
    ASSERT_EQ(s.selection().status, nav::TrackStatus::Tracking)
        << "seed " << seed << ": " << s.init_note();
    EXPECT_NEAR(s.selection().row_spacing, 1.0, 0.02);
  }
}

TEST(Selector, RealignSeatsEverySlotOnTheGivenLane) {
  auto s = initialised();  // rows 1.2 m apart
  // The lane centre 0.1 m to the left, the rows 0.2 rad to the left.
  s.realign(0.1, 0.2);
  const auto& sel = s.selection();
  EXPECT_EQ(sel.found_count, 0u);
  for (std::size_t i = 0; i < sel.lines.size(); ++i) {
    const auto& l = sel.lines[i].line;
    EXPECT_FALSE(sel.lines[i].found);
    EXPECT_TRUE(l.predicted);
    EXPECT_NEAR(std::atan(l.slope), 0.2, 1e-12);
    EXPECT_NEAR(l.perpendicular_offset(), 0.1 + (1.5 - static_cast<double>(i)) * 1.2, 1e-9) << i;
  }
  // Rows where the new slots are match them at once.
  s.update(rows(1.2, -0.1, 0.2));
  EXPECT_EQ(s.selection().found_count, 4u);
  // Nothing while initialising.
  nav::Selector fresh;
  fresh.realign(0.1, 0.2);
  EXPECT_FALSE(fresh.initialised());
}

TEST(Selector, RejectsOddLineCount) {
  nav::SelectorParams p;
  p.num_lines = 3;
  EXPECT_THROW(nav::Selector{p}, std::invalid_argument);
}

TEST(Selector, RejectsAnInitMinSupportOutsideZeroToOne) {
  nav::SelectorParams p;
  p.init_min_support = 1.5;
  EXPECT_THROW(nav::Selector{p}, std::invalid_argument);
  p.init_min_support = -0.1;
  EXPECT_THROW(nav::Selector{p}, std::invalid_argument);
}

}  // namespace
