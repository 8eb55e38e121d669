// The corridor check on synthetic scans: what it must stop for (boxes, posts, people) and what it
// must not (stems, in the lane or in the rows), and the gate's timing.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "engrais/obstacle/corridor.hpp"
#include "engrais/obstacle/gate.hpp"

namespace eo = engrais::obstacle;
using engrais::geometry::Point2;

namespace {

const double kBeam = std::numbers::pi / 359;  // the TiM's 0.5 degrees

struct Disc {
  double x, y, r;
};

// A front lidar at (0.5, 0) facing +x, 360 beams over 180 degrees, traced against discs and
// optional axis-aligned boxes; range noise sigma from a seeded engine, and dropped returns.
std::vector<Point2> scan(const std::vector<Disc>& discs, double sigma = 0.0, double dropout = 0.0,
                         unsigned seed = 1, const std::vector<std::array<double, 4>>& boxes = {},
                         double sensor_x = 0.5, int facing = +1) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma > 0 ? sigma : 1.0);
  std::bernoulli_distribution drop(dropout);
  std::vector<Point2> out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 360; ++i) {
    const double a =
        -std::numbers::pi / 2 + i * std::numbers::pi / 359 + (facing > 0 ? 0.0 : std::numbers::pi);
    const double dx = std::cos(a), dy = std::sin(a);
    double best = 1e9;
    for (const Disc& d : discs) {
      const double ox = d.x - sensor_x, oy = d.y;
      const double b = ox * dx + oy * dy;
      const double disc = b * b - (ox * ox + oy * oy - d.r * d.r);
      if (disc >= 0 && b - std::sqrt(disc) > 0.1) best = std::min(best, b - std::sqrt(disc));
    }
    for (const auto& box : boxes) {
      double t0 = 0, t1 = 1e9;
      bool hit = true;
      for (int k = 0; k < 2; ++k) {
        const double o = k == 0 ? sensor_x : 0.0, d = k == 0 ? dx : dy;
        const double lo = box[static_cast<std::size_t>(2 * k)],
                     hi = box[static_cast<std::size_t>(2 * k + 1)];
        if (std::abs(d) < 1e-12) {
          hit = hit && o >= lo && o <= hi;
          continue;
        }
        double u = (lo - o) / d, v = (hi - o) / d;
        if (u > v) std::swap(u, v);
        t0 = std::max(t0, u), t1 = std::min(t1, v);
      }
      if (hit && t0 <= t1) best = std::min(best, t0);
    }
    if (best > 4.0 || (dropout > 0 && drop(rng))) {
      out.push_back({nan, nan});
      continue;
    }
    if (sigma > 0) best += noise(rng);
    out.push_back({sensor_x + best * dx, best * dy});
  }
  return out;
}

// Two rows of stems 1.0 m apart (the narrowest paper lanes), every 0.1 m from x = 0 to 4 m,
// and weeds in the lane.
std::vector<Disc> lane_with_weeds() {
  std::vector<Disc> d;
  for (int i = 0; i <= 40; ++i)
    d.push_back({0.1 * i, -0.5, 0.02}), d.push_back({0.1 * i, 0.5, 0.02});
  for (const auto& [x, y] : {std::pair{1.2, 0.05}, {1.4, -0.12}, {1.9, 0.2}, {2.05, 0.0}})
    d.push_back({x, y, 0.02});
  return d;
}

// The two rows of a 1.0 m lane as engrais2 sows them, in the frame of a robot `offset` left of
// the lane centre and turned `yaw` to the rows: a crop every 0.05-0.30 m, each up to 0.1 m across
// its row's line, so that some stand 0.37 m from the robot, and one in five has a second crop
// 1-5 cm after it (engrais2 has such pairs: the lidar sees them as one blob up to 0.14 m wide).
std::vector<Disc> scattered_rows(unsigned seed, double offset = 0.0, double yaw = 0.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> step(0.05, 0.30), across(-0.1, 0.1), close(0.01, 0.05);
  std::bernoulli_distribution pair(0.2);
  std::vector<Disc> d;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const auto crop = [&](double x, double y) { d.push_back({c * x + s * y, -s * x + c * y, 0.02}); };
  for (const double row : {-0.5, 0.5})
    for (double x = -0.5; x < 4.5; x += step(rng)) {
      crop(x, row + across(rng) - offset);
      if (pair(rng)) crop(x + close(rng), row + across(rng) - offset);
    }
  return d;
}

}  // namespace

TEST(Corridor, ScatteredRowPlantsBesideTheWheelsStopNothing) {
  const eo::CorridorParams p;
  // The check as it was before the rows' rule: every blob judged as in the lane, and a stem
  // taken to read under 7 cm.
  eo::CorridorParams before = p;
  before.row_gap = p.min_row_gap + 1e-6;
  before.stem_width = 0.07;
  before.depth_step = 1e9;
  int blocked_without = 0;
  for (unsigned seed = 1; seed <= 60; ++seed)
    for (const double offset : {-0.03, 0.0, 0.03}) {
      const auto pts = scan(scattered_rows(seed, offset), 0.02, 0.02, seed);
      const auto r = eo::check_corridor(pts, {0.5, 0.0}, +1, p, kBeam);
      EXPECT_FALSE(r.blocked) << "seed " << seed << " offset " << offset << ": " << r.what << " at "
                              << r.distance << " m, " << r.lateral << " m";
      blocked_without += eo::check_corridor(pts, {0.5, 0.0}, +1, before, kBeam).blocked;
    }
  // The rows' plants do stand in the corridor and some read wider than 7 cm: so judged, a few
  // scans in a hundred stop the robot (3 of these 180), which at 40 scans a second is a stop
  // every few metres.
  EXPECT_GT(blocked_without, 0);
}

TEST(Corridor, RowsTurnedToTheRobotAreJudgedAcrossTheRows) {
  const eo::CorridorParams p;
  int blocked_straight = 0;
  for (unsigned seed = 1; seed <= 30; ++seed) {
    // The robot turned 0.2 rad to the rows, a leg among the left row's plants 1.4 m along the
    // rows, its inner edge 0.41 m from the robot's centre line across the rows: beside the
    // wheels once the robot follows the rows, 0.2 m from its centre line straight ahead.
    auto discs = scattered_rows(seed, 0.0, 0.2);
    discs.push_back({std::cos(0.2) * 1.4 + std::sin(0.2) * 0.47,
                     -std::sin(0.2) * 1.4 + std::cos(0.2) * 0.47, 0.06});
    const auto pts = scan(discs, 0.02, 0.02, seed);
    const auto r = eo::check_corridor(pts, {0.5, 0.0}, +1, p, kBeam, -0.2);
    EXPECT_FALSE(r.blocked) << "seed " << seed << ": " << r.what;
    blocked_straight += eo::check_corridor(pts, {0.5, 0.0}, +1, p, kBeam, 0.0).blocked;
  }
  // Taken across the robot instead, the leg is in its way.
  EXPECT_GT(blocked_straight, 20);
}

TEST(Corridor, ALegOrABoxOnARowLineStopsWhereTheWheelsWouldTouchIt) {
  const eo::CorridorParams p;
  for (unsigned seed = 1; seed <= 30; ++seed) {
    auto discs = scattered_rows(seed);
    // A leg (0.12 m) standing among the left row's plants, its inner edge 0.31 m from the centre
    // line: inside the wheels' outer edges (0.35 m).
    discs.push_back({1.6, 0.37, 0.06});
    const auto leg = eo::check_corridor(scan(discs, 0.02, 0.0, seed), {0.5, 0.0}, +1, p, kBeam);
    EXPECT_TRUE(leg.blocked) << "seed " << seed;
    // At the leg, or before it where a plant beside it reads as part of it.
    EXPECT_LT(leg.distance, 1.6 - 0.06 - 0.55 + 0.06) << "seed " << seed;
    EXPECT_GT(leg.distance, 1.6 - 0.06 - 0.55 - 0.2) << "seed " << seed;
    // The same leg 8 cm further out (inner edge 0.39 m) stands beside the wheels, as the row's
    // plants do: the robot passes it.
    discs.back().y = 0.45;
    EXPECT_FALSE(eo::check_corridor(scan(discs, 0.02, 0.0, seed), {0.5, 0.0}, +1, p, kBeam).blocked)
        << "seed " << seed;
    // A box on the right row line reaching 0.1 m inside the wheels.
    discs.pop_back();
    const auto box = eo::check_corridor(scan(discs, 0.02, 0.0, seed, {{{1.5, 1.8, -0.6, -0.25}}}),
                                        {0.5, 0.0}, +1, p, kBeam);
    EXPECT_TRUE(box.blocked) << "seed " << seed;
    EXPECT_LT(box.distance, 1.5 - 0.55 + 0.06) << "seed " << seed;
    EXPECT_GT(box.distance, 1.5 - 0.55 - 0.2) << "seed " << seed;
  }
}

TEST(Corridor, StemsInTheLaneAndTheRowsStopNothing) {
  const eo::CorridorParams p;
  for (unsigned seed = 1; seed <= 50; ++seed) {
    const auto r =
        eo::check_corridor(scan(lane_with_weeds(), 0.02, 0.02, seed), {0.5, 0.0}, +1, p, kBeam);
    EXPECT_FALSE(r.blocked) << "seed " << seed << ": " << r.what;
    EXPECT_GE(r.blobs, 2U) << "the weeds in the corridor are seen, as stems";
  }
}

TEST(Corridor, StemsOneBehindTheOtherAreStemsNotAnObject) {
  // Two weeds, the far one 6-9 cm behind the near one and just beside it as the lidar sees them:
  // their returns run on from one to the other within cluster_gap, and as one blob they often
  // read wider than a stem. A generated field stopped a robot for good before two such weeds.
  const eo::CorridorParams p;
  eo::CorridorParams uncut = p;
  uncut.depth_step = 1e9;
  int blocked = 0, blocked_uncut = 0, cases = 0;
  for (unsigned seed = 1; seed <= 40; ++seed)
    for (const double behind : {0.06, 0.07, 0.08, 0.09})
      for (const double near_x : {1.2, 1.6, 1.9}) {
        const double near_y = -0.1 + 0.01 * (seed % 5);
        // The far weed a beam and a half beyond the near one's outer edge, seen from the lidar.
        const double near_range = std::hypot(near_x - 0.5, near_y);
        const double far_range = near_range + behind;
        const double bearing =
            std::atan2(near_y, near_x - 0.5) - 0.02 / near_range - 0.02 / far_range - 1.5 * kBeam;
        const std::vector<Disc> discs{
            {near_x, near_y, 0.02},
            {0.5 + far_range * std::cos(bearing), far_range * std::sin(bearing), 0.02}};
        const auto pts = scan(discs, 0.02, 0.02, seed);
        blocked += eo::check_corridor(pts, {0.5, 0.0}, +1, p, kBeam).blocked;
        blocked_uncut += eo::check_corridor(pts, {0.5, 0.0}, +1, uncut, kBeam).blocked;
        ++cases;
      }
  // Not cut at the step, about one scan in ten of these pairs is an object; cut, hardly any is
  // (and the gate stops only for a sighting confirmed in consecutive checks).
  EXPECT_GT(blocked_uncut, cases / 20) << "of " << cases;
  EXPECT_LE(blocked, cases / 50) << "of " << cases << " (" << blocked_uncut << " uncut)";
}

TEST(Corridor, StemsSideBySideAreStemsWhereTheBeamBetweenSeesPastThemEveryScan) {
  // Two weeds side by side, a beam or two passing between them with nothing behind: a single
  // scan cannot tell that beam from a dropped echo on a post, and as one blob the two read
  // 9-11 cm wide. Generated fields stopped robots for good before such pairs. The previous scan
  // tells: its same beam saw nothing there too.
  const eo::CorridorParams p;
  int blocked = 0, blocked_alone = 0, cases = 0;
  for (unsigned seed = 1; seed <= 40; ++seed)
    for (const double gap : {1.2, 1.5, 1.8})  // beams between the weeds' edges
      for (const double near_x : {1.3, 1.6, 1.9}) {
        const double range = near_x - 0.5, y = -0.05 + 0.005 * (seed % 7);
        const double bearing = std::atan2(y, range) + 0.04 / range + gap * kBeam;
        const std::vector<Disc> discs{
            {near_x, y, 0.02}, {0.5 + range * std::cos(bearing), range * std::sin(bearing), 0.02}};
        const auto before = scan(discs, 0.02, 0.02, seed + 1000);
        const auto now = scan(discs, 0.02, 0.02, seed);
        blocked += eo::check_corridor(now, {0.5, 0.0}, +1, p, kBeam, 0.0, before).blocked;
        blocked_alone += eo::check_corridor(now, {0.5, 0.0}, +1, p, kBeam).blocked;
        ++cases;
      }
  EXPECT_GT(blocked_alone, cases / 10) << "of " << cases;
  EXPECT_LE(blocked, cases / 50) << "of " << cases << " (" << blocked_alone << " scan alone)";
}

TEST(Corridor, DroppedEchoesGivenThePreviousScanStillLeaveBoxesPostsAndPeople) {
  // With the realistic profile's dropped echoes (2 %), judged with the previous scan, every box,
  // 10 cm post and person is found in every scan where a single scan finds it.
  const eo::CorridorParams p;
  eo::CorridorParams legs_only = p;
  legs_only.stem_width = 0.15;  // only the pair rule finds the person
  const std::vector<std::array<double, 4>> box{{{1.55, 1.85, -0.15, 0.15}}};
  const std::vector<Disc> post{{1.6, 0.1, 0.05}}, person{{1.5, -0.1, 0.06}, {1.5, 0.1, 0.06}};
  int found[3] = {0, 0, 0}, found_alone[3] = {0, 0, 0};
  for (unsigned seed = 1; seed <= 60; ++seed) {
    const auto judge = [&](const std::vector<Disc>& discs,
                           const std::vector<std::array<double, 4>>& boxes,
                           const eo::CorridorParams& params, bool with_previous) {
      const auto before = scan(discs, 0.02, 0.02, seed + 1000, boxes);
      return eo::check_corridor(scan(discs, 0.02, 0.02, seed, boxes), {0.5, 0.0}, +1, params, kBeam,
                                0.0, with_previous ? before : std::vector<Point2>{});
    };
    for (const bool with_previous : {true, false}) {
      int* count = with_previous ? found : found_alone;
      count[0] += judge({}, box, p, with_previous).blocked;
      count[1] += judge(post, {}, p, with_previous).blocked;
      count[2] += judge(person, {}, legs_only, with_previous).what == "person (two legs)";
    }
  }
  EXPECT_EQ(found[0], 60);
  for (int k = 0; k < 3; ++k) {
    EXPECT_GE(found[k], found_alone[k]) << "case " << k;
    EXPECT_GE(found[k], 57) << "case " << k;
  }
}

TEST(Corridor, ABoxAheadIsAnObstacleAtItsDistance) {
  auto discs = lane_with_weeds();
  // A 0.3 m box whose near face is 1.0 m beyond the body end (x = 0.55); the weeds before it hide
  // parts of it, so it is seen in pieces, each still much wider than a stem.
  const auto r = eo::check_corridor(scan(discs, 0.02, 0.02, 3, {{{1.55, 1.85, -0.15, 0.15}}}),
                                    {0.5, 0.0}, +1, eo::CorridorParams{}, kBeam);
  ASSERT_TRUE(r.blocked);
  // Seen obliquely its face recedes steadily and is not cut into stems.
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const auto oblique = eo::check_corridor(scan({}, 0.02, 0.02, seed, {{{1.4, 1.7, 0.05, 0.35}}}),
                                            {0.5, 0.0}, +1, {}, kBeam);
    EXPECT_TRUE(oblique.blocked) << "seed " << seed;
    EXPECT_GT(oblique.width, 0.1) << "seed " << seed;
  }
  EXPECT_NE(r.what.find("object"), std::string::npos) << r.what;
  EXPECT_NEAR(r.distance, 1.0, 0.06);
  EXPECT_GT(r.width, 0.1);
  EXPECT_LT(r.width, 0.34);
}

TEST(Corridor, APostWiderThanAStemIsAnObstacle) {
  auto discs = lane_with_weeds();
  discs.push_back({1.1, -0.2, 0.05});  // a 10 cm post before the weeds
  const auto r = eo::check_corridor(scan(discs, 0.02, 0.0, 4), {0.5, 0.0}, +1, {}, kBeam);
  ASSERT_TRUE(r.blocked);
  EXPECT_NEAR(r.distance, 1.1 - 0.05 - 0.55, 0.06);
}

TEST(Corridor, TwoLegsArePersonEvenWhereEachLegLooksNarrow) {
  eo::CorridorParams p;
  // Legs of 0.12 m read as objects already; with a stem width above a leg's, only the pair rule
  // can find the person.
  p.stem_width = 0.15;
  auto discs = lane_with_weeds();
  discs.push_back({1.0, -0.1, 0.06});  // before the weeds, which would hide parts of them
  discs.push_back({1.0, 0.1, 0.06});
  const auto r = eo::check_corridor(scan(discs, 0.02, 0.0, 5), {0.5, 0.0}, +1, p, kBeam);
  ASSERT_TRUE(r.blocked);
  EXPECT_EQ(r.what, "person (two legs)");
  EXPECT_NEAR(r.distance, 1.0 - 0.06 - 0.55, 0.06);
  EXPECT_NEAR(r.lateral, 0.0, 0.05);  // each leg's centre is where the lidar sees its side
  // One leg alone is not a person under that rule.
  discs.pop_back();
  EXPECT_FALSE(eo::check_corridor(scan(discs, 0.02, 0.0, 5), {0.5, 0.0}, +1, p, kBeam).blocked);
}

TEST(Corridor, OutsideTheCorridorOrBeyondItsRangeIsNotChecked) {
  std::vector<Disc> discs{{2.0, 0.7, 0.2},   // beside the corridor (|y| > 0.4 + r)
                          {3.5, 0.0, 0.2}};  // 2.75 m beyond the body end, range 1.5 m
  EXPECT_FALSE(eo::check_corridor(scan(discs), {0.5, 0.0}, +1, {}, kBeam).blocked);
  eo::CorridorParams far;
  far.range = 3.0;
  EXPECT_TRUE(eo::check_corridor(scan(discs), {0.5, 0.0}, +1, far, kBeam).blocked);
}

TEST(Corridor, BehindIsTheBackLidarsCorridor) {
  const std::vector<Disc> discs{{-1.5, 0.0, 0.1}};
  const auto pts = scan(discs, 0.0, 0.0, 1, {}, -0.5, -1);
  const auto r = eo::check_corridor(pts, {-0.5, 0.0}, -1, {}, kBeam);
  ASSERT_TRUE(r.blocked);
  EXPECT_NEAR(r.distance, 1.5 - 0.1 - 0.55, 0.02);
  EXPECT_FALSE(eo::check_corridor(pts, {-0.5, 0.0}, +1, {}, kBeam).blocked);
}

TEST(Corridor, BadParametersAreNamed) {
  eo::CorridorParams p;
  p.range = -1;
  EXPECT_THROW(eo::validate(p), std::invalid_argument);
  p = {};
  p.leg_max_width = 0.01;
  EXPECT_THROW(eo::validate(p), std::invalid_argument);
  p = {};
  p.wheel_outer = 0.5;  // beyond the corridor's half width
  EXPECT_THROW(eo::validate(p), std::invalid_argument);
  p = {};
  p.row_gap = 0.1;  // below min_row_gap
  EXPECT_THROW(eo::validate(p), std::invalid_argument);
  p = {};
  p.depth_step = 0.0;
  EXPECT_THROW(eo::validate(p), std::invalid_argument);
}

TEST(ObstacleGate, ConfirmsThenHoldsUntilClearForTheClearTime) {
  eo::ObstacleGate gate({2.0, 2});
  eo::CorridorReport seen;
  seen.blocked = true;
  seen.what = "object 0.30 m wide";
  seen.distance = 1.0;
  const eo::CorridorReport clear;
  gate.observe(0.0, +1, seen);
  EXPECT_FALSE(gate.holding(0.0, +1)) << "one check is not enough";
  gate.observe(0.025, +1, clear);
  gate.observe(0.05, +1, seen);
  EXPECT_FALSE(gate.holding(0.05, +1)) << "the streak was broken";
  gate.observe(0.075, +1, seen);
  EXPECT_TRUE(gate.holding(0.075, +1));
  EXPECT_FALSE(gate.holding(0.075, -1)) << "driving away from it is allowed";
  EXPECT_FALSE(gate.holding(0.075, 0)) << "a spin is allowed";
  EXPECT_NE(gate.hold(0.075, +1).find("obstacle ahead: object 0.30 m wide 1.00 m"),
            std::string::npos)
      << gate.hold(0.075, +1);
  gate.observe(0.1, +1, clear);
  EXPECT_TRUE(gate.holding(2.0, +1));
  EXPECT_FALSE(gate.holding(2.075, +1));
}
