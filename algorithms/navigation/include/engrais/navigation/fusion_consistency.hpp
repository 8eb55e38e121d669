// The fusion's mount consistency check: while both lidars see the same rows, how far the front
// and back lines of a row disagree in the robot frame (with the mounts the fusion believes),
// filtered over time. With true mounts the two lines of a straight row coincide; a lidar turned
// by d rotates its lines by -d about itself, one moved sideways by e shifts them by -e, so a
// lasting disagreement says a mount is not where the graph puts it (a bracket bent by a bump)
// and the robot follows a lane that is not the one between its rows. engrais-calibrate then
// measures the mounts. The check cannot tell a mount from a row that bends: a bend of radius R
// reads as an angle of about 5 m / R, of opposite sign when the lane is driven the other way.
#pragma once

#include <cstddef>
#include <vector>

#include "engrais/geometry/types.hpp"
#include "engrais/navigation/fusion.hpp"
#include "engrais/navigation/odometry.hpp"
#include "engrais/navigation/types.hpp"

namespace engrais::navigation {

struct MountCheckParams {
  // Beyond these the disagreement is reported as exceeded. Two centimetres and two degrees of a
  // front lidar (the case) made the robot run 1.2 cm off its lane centre and crush crops
  // on engrais2; with true mounts the filtered values wander by up to about 0.02 rad and 0.02 m
  // on the paper fields (rows of jittered stems, a lidar seeing a row's first metres only).
  double angle_threshold = 0.03;   // rad, 1.7 deg
  double offset_threshold = 0.03;  // m, at the robot centre
  // The filter's time constant, counted over periods with shared rows only (a 10 m lane gives
  // about 40 s of them).
  double time_constant = 30.0;  // s
  // Lines shorter than this in the robot frame (a row's first or last metre) are not compared:
  // their direction is poorly known.
  double min_extent = 1.5;  // m
  // Periods that turn faster than this are left out: the two lidars' scans are not taken at
  // the same instant, and the rows' directions change between them.
  double max_turn_rate = 0.2;  // rad/s
  // A front and a back line are the same row within these (wide enough for a few degrees and
  // centimetres of mount error, narrower than a row spacing).
  double gate_angle = 0.15;       // rad
  double gate_offset = 0.25;      // m
  double max_row_angle = 0.35;    // rad: lines farther from the heading are not rows to compare
  double max_scan_offset = 0.03;  // s between the two lidars' line sets compared
};

struct MountCheck {
  bool valid = false;     // shared rows seen for at least one time constant
  double angle = 0.0;     // rad, front line direction minus back, filtered
  double offset = 0.0;    // m, front line minus back at the robot centre (perpendicular), filtered
  double observed = 0.0;  // s of periods with shared rows
  std::size_t pairs = 0;  // front/back line pairs of the period just closed
  bool exceeded = false;  // valid and beyond a threshold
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
  FusionParams fusion_;
  MountCheckParams params_;
  std::vector<Set> sets_[2];
  double last_close_ = 0.0;
  bool closed_once_ = false;
  MountCheck state_;
};

}  // namespace engrais::navigation
