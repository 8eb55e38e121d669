// The fusion's mount consistency check: while both lidars see the same rows, how far the front
// and back lines of a row disagree in the robot frame (with the mounts the fusion believes),
// averaged over the distance driven. With true mounts the two lines of a straight row coincide;
// a lidar turned by d rotates its lines by -d about itself, one moved sideways by e shifts them
// by -e, so a lasting disagreement says a mount is not where the graph puts it (a bracket bent
// by a bump) and the robot follows a lane that is not the one between its rows.
// engrais-calibrate then measures the mounts.
//
// The check cannot tell a mount from a row that bends: a bend of radius R reads as an angle of
// about 5 m / R (the two lidars see the arc ahead of and behind the robot), 0.05 rad for
// R = 100 m. Driving the lane the other way does not undo it (this robot keeps its heading and
// drives the next lane backward), and odometry's heading drifts too much over a lane to see the
// robot turning along the arc; a yaw error and a bend both are lines that do not run the way the
// robot moves. Rows bent to less than about 170 m (5 m / angle_threshold) are reported.
//
// Why it averages over metres, with weights. The two lidars never see the same stems at the
// same instant (one looks ahead of the robot, the other behind it), so each pair compares two
// straight-line fits of different stems, both extrapolated to the robot centre. Stems stand a few
// centimetres off their row's line (jitter), and a fit of a handful of them over 2-3 m is off by
// a few hundredths of a radian, which its lever arm to the robot centre turns into centimetres:
// single pairs disagree by 6-9 cm and 0.03-0.04 rad (RMS, engrais2 and engrais4) with true mounts.
// That error belongs to the stems in view, so it stays the same while the robot stands and changes
// only as it drives past them (over about the length a lidar's lines span): the evidence grows with
// the distance driven along shared rows, not with time. Each pair counts by the inverse of its two
// fits' variances (points, extent, lever arm to the centre: control_inputs.hpp), so a row's last
// metres seen ahead, or its first seen behind, count little; a Huber weight about the current
// estimate keeps a weed line paired with a row from pulling it.
#pragma once

#include <cstddef>
#include <vector>

#include "engrais/geometry/types.hpp"
#include "engrais/navigation/fusion.hpp"
#include "engrais/navigation/odometry.hpp"
#include "engrais/navigation/types.hpp"

namespace engrais::navigation {

struct MountCheckParams {
  // Beyond these the disagreement is reported as exceeded. What a mount error costs the robot:
  // the fusion weighs both lidars' lines of a row, so a disagreement d shifts (or turns) the
  // lane the robot follows by about d / 2. Below 3 cm and 0.03 rad that is 1.5 cm and 0.015 rad,
  // the order of the robot's own in-lane error (RMS 0.6-2.0 cm on the paper fields); the issue's
  // case, a front lidar 2 cm left and turned by 2 deg (0.035 rad at the centre), already put the
  // robot 1.2 cm off its lane centre and crushed crops on engrais2 (rows 1 m apart, stems up to
  // 10 cm off them).
  double angle_threshold = 0.03;   // rad, 1.7 deg
  double offset_threshold = 0.03;  // m, at the robot centre
  // The average forgets with the distance driven along shared rows: a pair seen this many
  // metres ago counts e^-1 of one seen now. Long enough for the stems' jitter to average out
  // (with true mounts the average stays within 1.8 cm and 0.016 rad on the paper fields, where
  // single pairs disagree by 6-9 cm RMS), short enough that a mount that moved is reported within
  // about one such distance.
  double distance_constant = 20.0;  // m
  // Nothing is reported before the robot has driven this far along rows both lidars saw (a
  // 10 m lane of the paper fields gives 5-7 m: the back lidar sees a row only once the robot is
  // in it, the front one loses it before its end).
  double min_distance = 10.0;  // m
  // The average must stay beyond a threshold over this distance before it is reported (counted
  // before it is valid too), so that a lane end seen askew does not raise it for one period.
  double persist_distance = 2.0;  // m
  // Without a known motion (a graph with no odometry) a period counts as this many metres per
  // second, the robot's cruise speed in a lane.
  double speed_without_odometry = 0.2;  // m/s
  // Lines shorter than this in the robot frame (a row's first or last metre) are not compared:
  // their direction is poorly known.
  double min_extent = 1.5;      // m
  std::size_t min_support = 4;  // points behind a line
  // Periods that turn faster than this are left out: the two lidars' scans are not taken at
  // the same instant, and the rows' directions change between them.
  double max_turn_rate = 0.2;  // rad/s
  // A front and a back line are the same row within these (wide enough for a few degrees and
  // centimetres of mount error, narrower than a row spacing).
  double gate_angle = 0.15;       // rad
  double gate_offset = 0.25;      // m
  double max_row_angle = 0.35;    // rad: lines farther from the heading are not rows to compare
  double max_scan_offset = 0.03;  // s between the two lidars' line sets compared
  // One stem's scatter about its row's line (range noise and jitter), which turns a fit's points
  // and extent into the variance the Huber weight normalises by.
  double point_sigma = 0.03;  // m
};

struct MountCheck {
  bool valid = false;     // shared rows driven along for at least min_distance
  double angle = 0.0;     // rad, front line direction minus back, averaged
  double offset = 0.0;    // m, front line minus back at the robot centre (perpendicular), averaged
  double observed = 0.0;  // s of periods with shared rows on both sides of the robot
  double distance = 0.0;  // m driven in those periods
  std::size_t pairs = 0;  // front/back line pairs of the period just closed
  bool exceeded = false;  // valid and beyond a threshold for persist_distance
};

class MountConsistency {
 public:
  explicit MountConsistency(FusionParams fusion = {}, MountCheckParams params = {});

  // One lidar's line set (lidar frame), as the fusion gets it.
  void add(LidarId lidar, double stamp, const geometry::LineList& lines);
  // Closes the period at `time` (s), `motion` the odometry's over it (invalid: not known).
  const MountCheck& close_window(double time, const Motion& motion);

  const MountCheck& state() const { return state_; }
  const MountCheckParams& params() const { return params_; }

 private:
  struct Set {
    double stamp;
    geometry::LineList lines;  // robot frame
  };
  // A decaying weighted mean.
  struct Average {
    double sum = 0.0;
    double weight = 0.0;
    double value() const { return weight > 0 ? sum / weight : 0.0; }
  };
  FusionParams fusion_;
  MountCheckParams params_;
  std::vector<Set> sets_[2];
  double last_close_ = 0.0;
  bool closed_once_ = false;
  Average angle_, offset_;
  double beyond_ = 0.0;  // m driven since the average went beyond a threshold
  MountCheck state_;
};

}  // namespace engrais::navigation
