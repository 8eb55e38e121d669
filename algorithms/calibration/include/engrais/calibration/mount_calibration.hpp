// Lidar mount calibration from a drive along a lane: each lidar's yaw and lateral offset relative
// to the robot, from the lines it saw (its own frame) and the wheels' measured rim speeds.
//
// What the rows can tell, and what they cannot. A row is a straight line, the same for both
// lidars; at an instant it has one direction gamma and one signed distance rho from the robot
// centre (the wheel axle's midpoint, the point the robot turns about). Lidar i, truly mounted at
// (x_i, y_i + e_i, theta_i + delta_i) where the graph says (x_i, y_i, theta_i), sees that row at
// direction phi_i = gamma - theta_i - delta_i and at distance r_i = rho - n(gamma).(x_i, y_i + e_i)
// from itself (n the row's normal). So:
//  - Both lidars at the same instant (they see the same row, ahead and behind): their rows must
//    coincide in the robot frame. This gives the yaw difference delta_f - delta_b exactly (an
//    apparent rotation of one line against the other) and, with it, the lateral offset
//    difference e_f - e_b (an apparent shift). No motion is needed for these two.
//  - One lidar over time, with the motion known: driving a distance dx along the robot's heading
//    changes rho by sin(gamma) dx, and turning about the centre leaves it unchanged. The drift of
//    a row across a lidar's view while the robot drives tells the row's true direction relative
//    to the heading; the direction the lidar reports differs from it by delta_i. This is how the
//    yaw common to both lidars is observed: it needs distance driven, only the odometry's
//    distance (not its heading, which slip corrupts), and the estimate's error from a distance
//    scale error (slip) is that error times the net lateral drift over the drive, which staying
//    in a lane keeps small.
//  - The lateral offset common to both lidars is not observable from rows: moving both lidars
//    sideways by e is the same picture as every row moved by -e, and neither the driving nor the
//    odometry says where the rows are. (Turning in place about the centre would tell it only at
//    second order, e (1 - cos turn), a few millimetres after a 0.35 rad spin.) It must be
//    anchored: by default the mean of the two lidars' lateral offsets keeps the graph's value
//    (the drawing); `anchor` can instead keep one lidar's, and `anchor_offset` gives the anchored
//    quantity's error when it was measured (a tape from the wheels). What stays unknown then
//    shifts the lane the robot follows, by that amount, and nothing else.
//  - The mounts' x (along the robot) are taken from the graph: they appear only through the
//    rows' small angles to the heading and through turns.
// Assumptions: the rows are straight and parallel (a bend of radius R reads as a yaw
// difference of about 5 m / R), the lines are of rows (weed lines are tolerated by the gates and
// the robust weights, but a drive among weeds gives less), and the wheels' rim speeds give the
// distance driven within a few percent.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "engrais/geometry/types.hpp"
#include "engrais/navigation/odometry.hpp"
#include "engrais/navigation/types.hpp"

namespace engrais::calibration {

using navigation::LidarId;
using navigation::Wheel;

// Which lateral offset keeps its graph value (plus anchor_offset): see above.
enum class LateralAnchor { Mean, Front, Back };

struct CalibrationParams {
  // The mounts the navigation's graph gives (the selector's `lidars:` block).
  geometry::Pose2 front_nominal{0.50, 0.0, 0.0};
  geometry::Pose2 back_nominal{-0.50, 0.0, 3.14159265358979323846};
  navigation::OdometryParams odometry;
  LateralAnchor anchor = LateralAnchor::Mean;
  double anchor_offset = 0.0;  // m, the anchored lateral error when it was measured

  // A line counts as a row when it runs within max_row_angle of the robot's heading and passes
  // within max_row_distance of the robot centre.
  double max_row_angle = 0.35;    // rad
  double max_row_distance = 3.0;  // m
  std::size_t min_support = 4;    // points behind a line

  // One row followed by one lidar from scan to scan, after the odometry's motion.
  double track_gate_distance = 0.05;  // m
  double track_gate_angle = 0.06;     // rad
  double track_max_gap = 0.5;         // s without the row before its track ends
  double min_track_distance = 0.5;    // m driven along a track for it to count

  // The same row seen by both lidars: scans at most pair_max_dt apart; the first pass pairs
  // with the graph's mounts and wide gates (errors of several degrees and centimetres), the
  // next ones with the estimate and narrow gates.
  double pair_max_dt = 0.015;  // s
  double pair_gate_angle = 0.15;
  double pair_gate_distance = 0.25;
  double pair_gate_angle_fine = 0.04;
  double pair_gate_distance_fine = 0.06;

  // A step of the drive counts as along the rows when it turns less than this per metre.
  double max_curvature = 0.3;  // rad/m

  // Refusals: what a drive must have given.
  double min_distance = 8.0;        // m driven along rows while tracking them
  std::size_t min_rows = 2;         // distinct rows, with at least one on each side of the robot
  std::size_t min_pairs = 200;      // rows seen by both lidars at once
  double max_yaw_sigma = 0.002;     // rad, one standard deviation of each yaw
  double max_offset_sigma = 0.002;  // m, of the lateral offset difference
};

struct MountCorrection {
  double yaw = 0.0;      // rad, true minus the graph's
  double lateral = 0.0;  // m, along the robot's y, true minus the graph's
  double yaw_sigma = 0.0;
  double lateral_sigma = 0.0;  // of the observable part (the difference); the anchor's own error
                               // is not included
};

struct CalibrationResult {
  bool ok = false;
  std::string reason;  // when !ok: what the drive lacked
  MountCorrection front, back;
  geometry::Pose2 front_mount, back_mount;  // the graph's mounts corrected
  double offset_difference = 0.0;           // m, e_front - e_back, observable
  double offset_difference_sigma = 0.0;
  // What the drive gave.
  double duration = 0.0;        // s between the first and the last line set
  double distance = 0.0;        // m driven (odometry)
  double along_distance = 0.0;  // m driven along rows while tracking them
  std::size_t rows = 0;         // distinct rows tracked
  std::size_t rows_left = 0, rows_right = 0;
  std::size_t pairs = 0;           // both lidars on one row at once, kept by the last pass
  std::size_t tracks = 0;          // row tracks used
  double pair_angle_rms = 0.0;     // rad, front-back residual after the fit
  double pair_distance_rms = 0.0;  // m
};

class MountCalibrator {
 public:
  explicit MountCalibrator(CalibrationParams params = {});

  // One line set of one lidar, lines in that lidar's frame, stamped in seconds. Sets may come
  // in any order; non-finite lines are ignored.
  void add_lines(LidarId lidar, double stamp, const geometry::LineList& lines);
  // One wheel's measured rim speed (m/s), as the motor bridges publish it.
  void add_wheel(Wheel wheel, double stamp, double speed);

  // Estimates the mounts from everything added; a result with ok false says why not.
  CalibrationResult solve() const;

  std::size_t line_sets() const { return scans_.size(); }
  const CalibrationParams& params() const { return params_; }

 private:
  struct Scan {
    double stamp;
    LidarId lidar;
    geometry::LineList lines;
  };
  struct Reading {
    double stamp;
    Wheel wheel;
    double speed;
  };
  CalibrationParams params_;
  std::vector<Scan> scans_;
  std::vector<Reading> readings_;
};

}  // namespace engrais::calibration
