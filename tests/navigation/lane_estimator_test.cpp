// The lane-relative estimate on synthetic motion: consistency of its covariance (normalised
// estimation error), growth without rows, gating of lines that are not the lane's rows.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engrais/navigation/lane_estimator.hpp"

namespace nav = engrais::navigation;

namespace {

// Truth in the lane frame: the robot's lateral position e (left of the centre > 0) and heading
// psi relative to the rows; the estimate's state is c = -e, alpha = -psi.
struct Truth {
  double e = 0.0, psi = 0.0;
};

}  // namespace

TEST(LaneEstimator, NormalisedErrorStaysWithinItsBoundsOnNoisyMotion) {
  // 200 runs of 60 periods: the robot weaves along a lane at 0.2 m/s, the odometry's yaw is
  // wrong by the process noise the estimator assumes, rows are measured with the noise its
  // information implies. The mean NEES of a consistent 2-state filter is 2; with 200 runs its
  // 99 % interval is about [1.73, 2.29] (chi-square with 400 degrees of freedom / 200).
  const nav::LaneEstimatorParams params;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  const int runs = 200;
  double nees_sum = 0.0;
  int samples = 0;
  for (int run = 0; run < runs; ++run) {
    nav::LaneEstimator est(params);
    Truth t{0.05 * n01(rng), 0.05 * n01(rng)};
    const double info_c = 200.0, info_a = 400.0;
    const double sc = std::sqrt(params.row_scatter * params.row_scatter / info_c);
    const double sa = std::sqrt(12.0 * params.row_scatter * params.row_scatter / info_a);
    const double rc = std::max(sc, params.min_offset_sigma);
    const double ra = std::max(sa, params.min_angle_sigma);
    ASSERT_EQ(est.correct(-t.e + rc * n01(rng), -t.psi + ra * n01(rng), info_c, info_a),
              nav::LaneUpdate::Started);
    for (int k = 0; k < 60; ++k) {
      const double ds = 0.05, dyaw = 0.02 * std::sin(0.3 * k);
      // True motion: heading and position drift by the process noise.
      const double yaw_err = params.angle_noise * std::sqrt(ds) * n01(rng);
      const double lat_err = params.offset_noise * std::sqrt(ds) * n01(rng);
      const double mid = t.psi + 0.5 * dyaw;
      t.e += ds * std::sin(mid) + lat_err;
      t.psi += dyaw + yaw_err;
      // Odometry reports the commanded motion in the robot frame.
      nav::Motion m{ds * std::cos(0.5 * dyaw), ds * std::sin(0.5 * dyaw), dyaw, ds, true};
      est.predict(m);
      if (k % 3 != 2) est.correct(-t.e + rc * n01(rng), -t.psi + ra * n01(rng), info_c, info_a);
      const nav::LaneState s = est.state();
      const double ec = s.centre + t.e, ea = s.angle + t.psi;
      // Diagonal NEES is enough here: the cross term is small after every update.
      nees_sum +=
          ec * ec / (s.centre_sigma * s.centre_sigma) + ea * ea / (s.angle_sigma * s.angle_sigma);
      ++samples;
    }
  }
  const double mean = nees_sum / samples;
  EXPECT_GT(mean, 1.0) << "the covariance is far too pessimistic";
  EXPECT_LT(mean, 3.0) << "the covariance is overconfident";
}

TEST(LaneEstimator, UncertaintyGrowsWithDistanceWithoutRows) {
  nav::LaneEstimator est;
  est.correct(0.0, 0.0, 200.0, 400.0);
  const double start = est.state().centre_sigma;
  double last = start;
  for (int k = 0; k < 20; ++k) {
    est.predict({0.05, 0.0, 0.0, 0.05, true});
    EXPECT_GT(est.state().centre_sigma, last);
    last = est.state().centre_sigma;
  }
  EXPECT_NEAR(est.state().unobserved, 1.0, 1e-9);
  // Standing still does not make it less sure or more.
  est.predict({0.0, 0.0, 0.0, 0.0, true});
  EXPECT_DOUBLE_EQ(est.state().centre_sigma, last);
  // Unknown motion does.
  est.predict({});
  EXPECT_GT(est.state().centre_sigma, last);
}

TEST(LaneEstimator, PredictionFollowsTheMotion) {
  nav::LaneEstimator est;
  est.correct(0.10, 0.2, 1e6, 1e6);
  // Forward 1 m while the rows run 0.2 rad to the left: the robot drifts right of the rows, so
  // the lane centre lies sin(0.2) m farther left; the 0.2 rad left turn then aligns the robot
  // with the rows.
  est.predict({1.0, 0.0, 0.2, 1.0, true});
  EXPECT_NEAR(est.state().centre, 0.10 + std::sin(0.2), 1e-12);
  EXPECT_NEAR(est.state().angle, 0.0, 1e-12);
  EXPECT_NEAR(est.state().along, std::cos(0.2), 1e-12);
}

TEST(LaneEstimator, WeedLineTwentyCentimetresOffDoesNotMoveTheEstimate) {
  nav::LaneEstimator est;
  est.correct(0.0, 0.0, 200.0, 400.0);
  for (int k = 0; k < 10; ++k) {
    est.predict({0.05, 0.0, 0.0, 0.05, true});
    est.correct(0.0, 0.0, 200.0, 400.0);
  }
  const nav::LaneState before = est.state();
  // Four periods in a row of a strong line 0.20 m off (below the restart count).
  for (int k = 0; k < est.params().max_rejects; ++k) {
    EXPECT_EQ(est.correct(0.20, 0.0, 200.0, 400.0), nav::LaneUpdate::Rejected);
    EXPECT_DOUBLE_EQ(est.state().centre, before.centre);
  }
  EXPECT_GT(est.last_distance(), est.params().gate);
  // Weak ones never restart it, however many.
  for (int k = 0; k < 20; ++k)
    EXPECT_EQ(est.correct(0.20, 0.0, 10.0, 20.0), nav::LaneUpdate::Rejected);
  EXPECT_DOUBLE_EQ(est.state().centre, before.centre);
}

TEST(LaneEstimator, PersistentStrongDisagreementRestarts) {
  nav::LaneEstimator est;
  est.correct(0.0, 0.0, 200.0, 400.0);
  nav::LaneUpdate last = nav::LaneUpdate::None;
  for (int k = 0; k <= est.params().max_rejects; ++k) last = est.correct(0.3, 0.0, 200.0, 400.0);
  EXPECT_EQ(last, nav::LaneUpdate::Restarted);
  EXPECT_NEAR(est.state().centre, 0.3, 1e-12);
}

TEST(LaneEstimator, StrongDisagreementsThatDisagreeWithEachOtherNeverRestart) {
  nav::LaneEstimator est;
  est.correct(0.0, 0.0, 200.0, 400.0);
  // A sparse weedy row: a strong but different wrong line each period (0.4 m left, 0.4 m right,
  // turned), for many periods; the estimate stays where it was.
  const double offsets[] = {0.4, -0.4, 0.25, -0.3};
  const double angles[] = {0.0, 0.3, -0.3, 0.1};
  for (int k = 0; k < 40; ++k)
    EXPECT_EQ(est.correct(offsets[k % 4], angles[k % 4], 200.0, 400.0), nav::LaneUpdate::Rejected);
  EXPECT_DOUBLE_EQ(est.state().centre, 0.0);
  // The same wrong line a few times, interrupted by another one, starts the count anew.
  for (int k = 0; k < est.params().max_rejects; ++k) est.correct(0.4, 0.0, 200.0, 400.0);
  EXPECT_EQ(est.correct(-0.4, 0.0, 200.0, 400.0), nav::LaneUpdate::Rejected);
  for (int k = 0; k < est.params().max_rejects; ++k)
    EXPECT_EQ(est.correct(0.4, 0.0, 200.0, 400.0), nav::LaneUpdate::Rejected);
  EXPECT_EQ(est.correct(0.4, 0.0, 200.0, 400.0), nav::LaneUpdate::Restarted);
  EXPECT_NEAR(est.state().centre, 0.4, 1e-9);
}

TEST(LaneEstimator, NoRestartWhileTheRowsRunSteeplyAcrossTheRobot) {
  nav::LaneEstimator est;
  est.correct(0.0, 0.5, 200.0, 400.0);
  // In a headland turn: the same strong stub, steeply across, for many periods.
  for (int k = 0; k < 20; ++k)
    EXPECT_EQ(est.correct(0.4, 0.7, 200.0, 400.0), nav::LaneUpdate::Rejected);
  EXPECT_DOUBLE_EQ(est.state().centre, 0.0);
}

TEST(LaneEstimator, NoRestartOnALevelLineWhileTheEstimateIsStillTurned) {
  nav::LaneEstimator est;
  est.correct(0.0, 0.0, 200.0, 400.0);
  // The turn's diagonal leg: the odometry has the rows running 0.65 rad across the robot, below
  // correct_max_angle, so lines still try to correct it.
  est.predict({0.0, 0.0, -0.65, 0.0, true});
  ASSERT_LT(est.state().angle, est.params().correct_max_angle);
  // A weed streak in the headland, level with the robot, strong and steady for many periods.
  for (int k = 0; k < 20; ++k)
    EXPECT_EQ(est.correct(-1.0, 0.17, 200.0, 400.0), nav::LaneUpdate::Rejected);
  EXPECT_NEAR(est.state().angle, 0.65, 1e-12);
  EXPECT_NEAR(est.state().centre, 0.0, 1e-12);
}

TEST(LaneEstimator, NoLineCorrectsItInTheMiddleOfAHeadlandTurn) {
  nav::LaneEstimator est;
  est.correct(0.0, 0.0, 200.0, 400.0);
  // The robot spins right, a little beyond correct_max_angle: the rows now run that far to its
  // left.
  const double spin = est.params().correct_max_angle + 0.1;
  est.predict({0.0, 0.0, -spin, 0.0, true});
  const nav::LaneState turned = est.state();
  ASSERT_NEAR(turned.angle, spin, 1e-12);
  // A line of row ends a little off the prediction, strong and steady, well inside the gate.
  for (int k = 0; k < 10; ++k)
    EXPECT_EQ(est.correct(0.05, spin - 0.08, 200.0, 400.0), nav::LaneUpdate::None);
  EXPECT_DOUBLE_EQ(est.state().centre, turned.centre);
  EXPECT_DOUBLE_EQ(est.state().angle, turned.angle);
  // Facing along the rows again, they correct it.
  est.predict({0.0, 0.0, spin - 0.05, 0.0, true});
  EXPECT_EQ(est.correct(0.02, 0.05, 200.0, 400.0), nav::LaneUpdate::Accepted);
}

TEST(LaneEstimator, AfterAGapRowsThatAgreeWithinTheGrownUncertaintyAreAccepted) {
  nav::LaneEstimator est;
  est.correct(0.0, 0.0, 200.0, 400.0);
  for (int k = 0; k < 60; ++k) est.predict({0.05, 0.0, 0.0, 0.05, true});  // 3 m blind
  const double sigma = est.state().centre_sigma;
  EXPECT_GT(sigma, 0.02);
  EXPECT_EQ(est.correct(1.5 * sigma, 0.0, 200.0, 400.0), nav::LaneUpdate::Accepted);
  EXPECT_LT(est.state().centre_sigma, 0.5 * sigma);
}

TEST(LaneEstimator, LaneShiftMovesTheCentreByWholeSpacings) {
  nav::LaneEstimator est;
  est.correct(-0.9, 0.0, 200.0, 400.0);
  est.shift_lanes(1, 1.0);
  EXPECT_NEAR(est.state().centre, 0.1, 1e-12);
}

TEST(LaneEstimator, RejectsInconsistentParameters) {
  nav::LaneEstimatorParams p;
  p.gate = 0.0;
  EXPECT_THROW(nav::LaneEstimator{p}, std::invalid_argument);
  p = {};
  p.row_scatter = std::nan("");
  EXPECT_THROW(nav::LaneEstimator{p}, std::invalid_argument);
}
