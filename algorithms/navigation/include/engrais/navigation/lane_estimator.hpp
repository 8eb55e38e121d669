// The lane-relative state estimate: where the lane centre lies from the robot and how the rows
// run, with its covariance, predicted from the robot's own motion (wheel odometry) and
// corrected by the rows selected each control period.
//
// State, robot frame: c, the perpendicular offset of the lane centre line (> 0 when it lies left
// of the robot), and alpha, the rows' direction (> 0 when they point left, i.e. the robot is
// yawed right of them). Driving (dx, dy) then turning dyaw moves them to
//   c' = c + sin(alpha) dx - cos(alpha) dy,   alpha' = alpha - dyaw,
// and slip makes that prediction drift: the covariance grows with the distance driven and the
// angle turned, so a stretch without rows in view (a hole, sparse crops, the headland) is
// crossed on the estimate for as long as its uncertainty allows, and that uncertainty, not a
// fixed time, decides when the robot must slow down or stop. A measurement far outside the
// predicted uncertainty (a weed line taken for a row, the next lane's row) is gated out
// (Mahalanobis distance); only a run of strong rejected measurements restarts the estimate.
#pragma once

#include <optional>

#include "engrais/navigation/odometry.hpp"
#include "engrais/navigation/types.hpp"

namespace engrais::navigation {

struct LaneEstimatorParams {
  // Process noise. A differential-drive robot on soil slips a few percent, and what matters is
  // how unequal the two wheels' slip is: 1 % of difference over a 0.55 m track turns the robot
  // by about 0.018 rad per metre driven, a random walk rather than a bias. These are per square
  // root of the distance (or angle) because independent slip errors add up in variance.
  double offset_noise = 0.01;  // m per sqrt(m) driven: sideways slip, wheel placement
  double angle_noise = 0.02;   // rad per sqrt(m) driven: unequal wheel slip
  double spin_noise = 0.03;    // rad per sqrt(rad) turned: slip while spinning in place
  // Per period without a trusted motion (no or stale odometry): the robot may have moved.
  double unknown_motion_offset = 0.03;  // m
  double unknown_motion_angle = 0.03;   // rad
  // Measurement noise: the scatter of the plants about their row's line (stem size, sowing
  // jitter, the lidar's own noise), shared by the plants of one line, and a floor for what a
  // line fit can know however many plants it has (a row's line is bent by weeds next to it
  // and by the plants' own lean, errors that more points do not average out).
  double row_scatter = 0.05;       // m, one plant about its row line
  double min_offset_sigma = 0.01;  // m
  double min_angle_sigma = 0.01;   // rad
  // Gate on the squared Mahalanobis distance of the innovation: 13.8 is chi-square with two
  // degrees of freedom at 99.9 %, so a consistent measurement is almost never refused.
  double gate = 13.8;
  // A run of more than this many rejected measurements in a row, each about as informative as
  // the ones accepted so far (restart_min_information times their running mean), and all
  // agreeing with one another, means the estimate is what is wrong: it restarts from them. The
  // rejected measurements are followed as a second, challenging estimate (predicted with the
  // same motion, gated the same way); one that disagrees with it starts the challenge anew, so
  // scattered junk (weed lines, a sparse row fitted badly, a different one each period) never
  // restarts the estimate. Weak ones (a row end joined to a weed, a few plants far behind) are
  // not counted.
  int max_rejects = 4;
  // Nor while the rows run steeply across the robot (a headland turn), by the estimate or by the
  // challenging lines: what the lidars see then is row ends, stubs and weed streaks, consistent
  // from one period to the next because the robot moves slowly, and the estimate rests on the
  // odometry until the robot faces along the rows again.
  double restart_max_angle = 0.35;  // rad
  double restart_min_information = 0.25;
  // While the estimate's rows run more steeply than this across the robot (the middle of a
  // headland turn), no line corrects it: seen at such angles, a line of row ends, the ragged
  // stubs of several rows or a weed patch is as straight and as steady as a row, and one
  // accepted there drags the estimate and with it where the turn ends (half a lane off on a
  // ragged field). That part of the turn is crossed on the odometry alone, whose uncertainty
  // grows meanwhile. Below it the rows seen obliquely still correct the spin's slip, which the
  // entry into the next lane needs: at 0.5 rad engrais2's entries after a turn grazed a crop in
  // 5 of 20 centred runs against 2 (the turn's diagonal leg runs at 0.70-0.75 rad).
  double correct_max_angle = 0.7;  // rad
};

enum class LaneUpdate { None, Accepted, Rejected, Restarted, Started };

const char* to_string(LaneUpdate u);

class LaneEstimator {
 public:
  explicit LaneEstimator(LaneEstimatorParams params = {});

  // The robot's motion since the previous call.
  void predict(const Motion& motion);

  // One period's measurement of the lane centre and the rows' direction (either may be
  // missing), with the information behind each (the summed line weights of
  // control_inputs.hpp: offset_weight and slope_weight, in plants and plants m^2).
  LaneUpdate correct(const std::optional<double>& centre, const std::optional<double>& angle,
                     double offset_information, double slope_information);

  // The robot now stands `lanes` lanes toward +y (> 0) of where it stood; d the row spacing.
  void shift_lanes(int lanes, double row_spacing);

  void reset();
  LaneState state() const;
  int rejects() const { return rejects_; }
  // Squared Mahalanobis distance of the last measurement tried (NaN when none).
  double last_distance() const { return last_distance_; }
  const LaneEstimatorParams& params() const { return params_; }

 private:
  // A Gaussian over (centre, angle).
  struct Belief {
    double x[2] = {0.0, 0.0};           // centre, angle
    double p[2][2] = {{0, 0}, {0, 0}};  // covariance
  };
  struct Measurement {
    bool has_c = false, has_a = false;
    double c = 0.0, a = 0.0;    // centre, angle
    double rc = 0.0, ra = 0.0;  // their variances
  };
  // Moves `b` with the robot's motion; returns the distance driven along the rows.
  double predict(Belief& b, const Motion& m) const;
  // Squared Mahalanobis distance of `z` from `b`; NaN when it cannot be computed.
  static double distance(const Belief& b, const Measurement& z);
  static void update(Belief& b, const Measurement& z);
  static Belief start_from(const Measurement& z);

  LaneEstimatorParams params_;
  bool valid_ = false;
  Belief belief_;
  bool challenged_ = false;
  Belief challenger_;  // what the rejected measurements say, while they agree
  double along_ = 0.0;
  double unobserved_ = 0.0;
  int rejects_ = 0;
  double information_ = 0.0;  // running mean offset information of accepted measurements
  double last_distance_ = 0.0;
};

}  // namespace engrais::navigation
