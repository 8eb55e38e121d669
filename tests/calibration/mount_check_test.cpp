#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "engrais/navigation/fusion_consistency.hpp"

namespace nav = engrais::navigation;
namespace geo = engrais::geometry;

namespace {

// The rows y = Y of the robot frame (straight, along the heading) as a lidar truly mounted at
// `mount` sees them, in its own frame.
// `tilt`: each row's line turned toward the lidar at short range (the stems' near faces), by the
// same angle in every lidar's own frame, opposite for rows left and right of it.
geo::LineList seen_from(const geo::Pose2& mount, std::mt19937_64* rng = nullptr,
                        double tilt = 0.0) {
  std::normal_distribution<double> noise(0.0, 0.005);
  geo::LineList lines;
  for (const double row : {-1.5, -0.5, 0.5, 1.5}) {
    const double qx = (row - mount.y) * std::sin(mount.yaw);
    const double qy = (row - mount.y) * std::cos(mount.yaw);
    geo::Line l;
    l.slope = std::tan(-mount.yaw) + (qy > 0 ? tilt : -tilt) + (rng ? noise(*rng) : 0.0);
    l.intercept = qy - l.slope * qx + (rng ? noise(*rng) : 0.0);
    l.x_min = 0.3;
    l.x_max = 3.5;
    l.support = 20;
    lines.push_back(l);
  }
  return lines;
}

nav::Motion straight(double distance) {
  nav::Motion m;
  m.dx = distance;
  m.distance = distance;
  m.valid = true;
  return m;
}

// Feeds `seconds` of 40 Hz line sets of both lidars (true mounts) into the check, periods of
// 0.25 s driving straight (0.2 m/s unless `motion` says otherwise); returns the last state.
nav::MountCheck drive(nav::MountConsistency& check, const geo::Pose2& front, const geo::Pose2& back,
                      double seconds, double t0 = 0.0, const nav::Motion& motion = straight(0.05)) {
  std::mt19937_64 rng(7);
  nav::MountCheck last;
  for (int period = 0; period < static_cast<int>(seconds / 0.25); ++period) {
    for (int k = 0; k < 10; ++k) {
      const double t = t0 + period * 0.25 + k * 0.025;
      check.add(nav::LidarId::Front, t, seen_from(front, &rng));
      check.add(nav::LidarId::Back, t, seen_from(back, &rng));
    }
    last = check.close_window(t0 + (period + 1) * 0.25, motion);
  }
  return last;
}

constexpr double kPi = std::numbers::pi;
const geo::Pose2 kFront{0.5, 0.0, 0.0};
const geo::Pose2 kBack{-0.5, 0.0, kPi};

TEST(MountCheck, TrueMountsAgree) {
  nav::MountConsistency check;
  const auto c = drive(check, kFront, kBack, 80.0);
  EXPECT_TRUE(c.valid);
  EXPECT_FALSE(c.exceeded);
  EXPECT_NEAR(c.angle, 0.0, 0.002);
  EXPECT_NEAR(c.offset, 0.0, 0.002);
  EXPECT_NEAR(c.distance, 15.95, 1e-9);  // the first period has no length
  EXPECT_EQ(c.pairs, 40u);               // ten set pairs of four rows
}

TEST(MountCheck, TheStemsNearFacesDoNotRaiseIt) {
  // 13 mrad of near-face tilt: front minus back is +26 mrad on one side and -26 on the other,
  // beyond the threshold either way; only the two sides together say the mounts agree. Rows are
  // missing on one side now and then (holes), which must not bias it either.
  nav::MountConsistency check;
  nav::MountCheck c;
  for (int period = 0; period < 320; ++period) {
    for (int k = 0; k < 10; ++k) {
      const double t = period * 0.25 + k * 0.025;
      auto front = seen_from(kFront, nullptr, 0.013);
      if (period % 3 == 0) front.erase(front.begin());  // the right outer row unseen
      check.add(nav::LidarId::Front, t, front);
      check.add(nav::LidarId::Back, t, seen_from(kBack, nullptr, 0.013));
    }
    c = check.close_window((period + 1) * 0.25, straight(0.05));
  }
  EXPECT_TRUE(c.valid);
  EXPECT_FALSE(c.exceeded);
  EXPECT_NEAR(c.angle, 0.0, 0.002);
}

TEST(MountCheck, ATurnedAndShiftedFrontLidarIsReported) {
  // The case: the front lidar 2 cm to the left and turned by 2 deg; the fusion believes
  // the graph. Its lines turn by -2 deg; at the robot centre the shift (-2 cm) and the turn
  // about the lidar (+0.5 m x sin 2 deg) nearly cancel, so the angle is what tells.
  nav::MountConsistency check;
  const double d = 0.035;
  const auto c = drive(check, {0.5, 0.02, d}, kBack, 80.0);
  EXPECT_TRUE(c.valid);
  EXPECT_TRUE(c.exceeded);
  EXPECT_NEAR(c.angle, -d, 0.002);
  EXPECT_NEAR(c.offset, -0.02 + 0.5 * std::sin(d), 0.002);
}

TEST(MountCheck, AShiftedBackLidarIsReportedByItsOffset) {
  nav::MountConsistency check;
  const auto c = drive(check, kFront, {-0.5, 0.05, kPi}, 80.0);
  EXPECT_TRUE(c.exceeded);
  EXPECT_NEAR(c.angle, 0.0, 0.002);
  EXPECT_NEAR(c.offset, 0.05, 0.002);
}

TEST(MountCheck, NothingIsReportedBeforeTheMinimumDistance) {
  nav::MountConsistency check;
  const auto early = drive(check, kFront, {-0.5, 0.05, kPi}, 45.0);  // 9 m
  EXPECT_FALSE(early.valid);
  EXPECT_FALSE(early.exceeded);
  EXPECT_NEAR(early.offset, 0.05, 0.003);  // measured, not yet trusted
  // Beyond the threshold all along: reported as soon as it is valid, at 10 m.
  const auto valid = drive(check, kFront, {-0.5, 0.05, kPi}, 10.0, 45.0);  // 11 m
  EXPECT_TRUE(valid.valid);
  EXPECT_TRUE(valid.exceeded);
}

TEST(MountCheck, ANewErrorIsReportedOnlyOnceItLasts) {
  // The back lidar moves by 5 cm after 16 m of true mounts: the average crosses 3 cm once the
  // new metres x outweigh the old ones by 3 to 2, (1 - u) = 1.5 (1 - e^(-16 / 20)) u with
  // u = e^(-x / 20), and is reported 2 m later.
  nav::MountConsistency check;
  drive(check, kFront, kBack, 80.0);
  double crossed = -1.0, reported = -1.0;
  for (int second = 0; second < 200 && reported < 0; ++second) {
    const auto c = drive(check, kFront, {-0.5, 0.05, kPi}, 1.0, 80.0 + second);
    if (crossed < 0 && c.offset > 0.03) crossed = c.distance;
    if (c.exceeded) reported = c.distance;
  }
  ASSERT_GT(crossed, 0.0);
  const double old_weight = 1.0 - std::exp(-15.95 / 20.0);
  EXPECT_NEAR(crossed - 15.95, -20.0 * std::log(1.0 / (1.0 + 1.5 * old_weight)), 0.5);
  EXPECT_NEAR(reported - crossed, 2.0, 0.25);
}

TEST(MountCheck, StandingStillAddsNoEvidence) {
  // A robot stopped in a lane sees the same stems for as long as it stands: ten minutes of one
  // view are worth no more than the period that first saw it, and must not outweigh the metres
  // driven before.
  nav::MountConsistency check;
  drive(check, kFront, kBack, 80.0);
  const auto still = drive(check, kFront, {-0.5, 0.05, kPi}, 600.0, 80.0, straight(0.0));
  EXPECT_NEAR(still.offset, 0.0, 0.002);
  EXPECT_FALSE(still.exceeded);
  EXPECT_NEAR(still.distance, 15.95, 1e-9);
}

TEST(MountCheck, TurningPeriodsAreLeftOut) {
  nav::MountConsistency check;
  nav::Motion spin;
  spin.dyaw = 0.2;  // 0.8 rad/s over a 0.25 s period
  spin.valid = true;
  const auto c = drive(check, kFront, {-0.5, 0.05, kPi}, 80.0, 0.0, spin);
  EXPECT_EQ(c.pairs, 0u);
  EXPECT_EQ(c.observed, 0.0);
  EXPECT_FALSE(c.valid);
}

TEST(MountCheck, TheAverageFollowsAMountThatMoves) {
  // A bump moves the back lidar by 5 cm after 16 m: three distance constants (60 m) later the
  // average says so.
  nav::MountConsistency check;
  drive(check, kFront, kBack, 80.0);
  const auto c = drive(check, kFront, {-0.5, 0.05, kPi}, 300.0, 80.0);
  EXPECT_TRUE(c.exceeded);
  EXPECT_NEAR(c.offset, 0.05, 0.05 * std::exp(-3.0) + 0.002);
}

// Rows of jittered stems and what each lidar's line fit makes of them: straight-line least
// squares over the stems a lidar sees (its own frame), as findlines gives them.
class JitteredRows {
 public:
  JitteredRows(double jitter, double pitch, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> across(0.0, jitter);
    for (std::size_t r = 0; r < 4; ++r)
      for (double x = 0.0; x < kLength; x += pitch)
        stems_[r].push_back({x, kRows[r] + across(rng), 1.0});
  }

  // The rows seen from a robot at (x, 0) heading along them, by a lidar truly at `mount`
  // looking at robot-frame x within [near, far] (negative for the back lidar).
  geo::LineList seen(double robot_x, const geo::Pose2& mount, double near, double far) const {
    const double c = std::cos(mount.yaw), s = std::sin(mount.yaw);
    geo::LineList lines;
    for (const auto& row : stems_) {
      double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, lo = 1e9, hi = -1e9;
      const double from = robot_x + std::min(near, far), to = robot_x + std::max(near, far);
      auto p = std::lower_bound(row.begin(), row.end(), from,
                                [](const geo::Point2& a, double x) { return a.x < x; });
      for (; p != row.end() && p->x <= to; ++p) {
        const double rx = p->x - robot_x;
        // Into the lidar's frame.
        const double dx = rx - mount.x, dy = p->y - mount.y;
        const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
        n += 1;
        sx += lx;
        sy += ly;
        sxx += lx * lx;
        sxy += lx * ly;
        lo = std::min(lo, lx);
        hi = std::max(hi, lx);
      }
      if (n < 4) continue;
      geo::Line l;
      l.slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
      l.intercept = (sy - l.slope * sx) / n;
      l.x_min = lo;
      l.x_max = hi;
      l.support = static_cast<std::size_t>(n);
      lines.push_back(l);
    }
    return lines;
  }

  static constexpr double kLength = 300.0;
  static constexpr double kRows[4] = {-1.5, -0.5, 0.5, 1.5};

 private:
  std::vector<geo::Point2> stems_[4];
};

struct JitterRun {
  nav::MountCheck last;
  double max_angle = 0.0, max_offset = 0.0;          // of the average once valid
  double raw_max_angle = 0.0, raw_max_offset = 0.0;  // of single set pairs, same row
  double first_exceeded = -1.0;                      // m driven
};

// Drives `metres` at 0.2 m/s along the jittered rows with the given true mounts (the check
// believes the nominal ones).
JitterRun drive_jittered(const JitteredRows& rows, const geo::Pose2& front, const geo::Pose2& back,
                         double metres) {
  nav::MountConsistency check;
  JitterRun run;
  double x = 1.0;
  for (int period = 0; x < metres; ++period) {
    for (int k = 0; k < 10; ++k) {
      const double t = period * 0.25 + k * 0.025;
      const auto f = rows.seen(x, front, 0.8, 4.0);
      const auto b = rows.seen(x, back, -0.8, -3.5);
      check.add(nav::LidarId::Front, t, f);
      check.add(nav::LidarId::Back, t, b);
      // What one pair says about the inner left row, in the robot frame of the true mounts.
      if (f.size() == 4 && b.size() == 4) {
        const double fa = std::atan(f[2].slope) + front.yaw;
        const double ba = std::atan(b[1].slope) + back.yaw - kPi;
        run.raw_max_angle = std::max(run.raw_max_angle, std::abs(fa - ba));
      }
      x += 0.005;
    }
    run.last = check.close_window((period + 1) * 0.25, straight(0.05));
    if (run.last.valid) {
      run.max_angle = std::max(run.max_angle, std::abs(run.last.angle));
      run.max_offset = std::max(run.max_offset, std::abs(run.last.offset));
    }
    if (run.last.exceeded && run.first_exceeded < 0) run.first_exceeded = run.last.distance;
  }
  return run;
}

TEST(MountCheck, JitteredRowsWithTrueMountsRaiseNothing) {
  // Stems 4 cm (one sigma) off their rows every 0.3 m: single pairs disagree beyond the
  // threshold, the average over the metres driven does not.
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const JitteredRows rows(0.04, 0.3, seed);
    const auto run = drive_jittered(rows, kFront, kBack, 250.0);
    SCOPED_TRACE(seed);
    EXPECT_TRUE(run.last.valid);
    EXPECT_GT(run.raw_max_angle, 0.03);
    EXPECT_FALSE(run.last.exceeded);
    EXPECT_LT(run.first_exceeded, 0.0);
    EXPECT_LT(run.max_angle, 0.015);
    EXPECT_LT(run.max_offset, 0.015);
    std::printf("seed %d: single pairs up to %.4f rad, the average up to %.4f rad, %.4f m\n",
                static_cast<int>(seed), run.raw_max_angle, run.max_angle, run.max_offset);
  }
}

TEST(MountCheck, JitteredRowsWithATurnedLidarAreReported) {
  // 2.5 deg (0.044 rad) of front yaw: reported within the first 20 m; 4 cm of back offset too.
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const JitteredRows rows(0.04, 0.3, seed);
    SCOPED_TRACE(seed);
    const auto turned = drive_jittered(rows, {0.5, 0.0, 0.0436}, kBack, 60.0);
    EXPECT_TRUE(turned.last.exceeded);
    EXPECT_GT(turned.first_exceeded, 0.0);
    EXPECT_LT(turned.first_exceeded, 20.0);
    EXPECT_NEAR(turned.last.angle, -0.0436, 0.01);
    const auto shifted = drive_jittered(rows, kFront, {-0.5, 0.04, kPi}, 60.0);
    EXPECT_TRUE(shifted.last.exceeded);
    EXPECT_LT(shifted.first_exceeded, 20.0);
    EXPECT_NEAR(shifted.last.offset, 0.04, 0.01);
  }
}

}  // namespace
