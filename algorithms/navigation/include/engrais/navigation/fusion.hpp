// Fusion of the front and back lidars' lines and points over one control period (250 ms):
// everything is brought into the robot frame, and a row seen by both lidars becomes one line.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "engrais/geometry/types.hpp"
#include "engrais/navigation/types.hpp"

namespace engrais::navigation {

struct FusionParams {
  // Mounting poses in the robot frame (URDF: +-0.50 m, the back one facing backward).
  geometry::Pose2 front_pose{0.50, 0.0, 0.0};
  geometry::Pose2 back_pose{-0.50, 0.0, 3.14159265358979323846};
  // Absolute "same row" tolerances: ratio tests divide by zero for a row through the sensor.
  double same_slope_tolerance = 0.1;      // |a1 - a2|
  double same_intercept_tolerance = 0.2;  // m, |b1 - b2| at x = 0 of the robot frame
  double max_abs_slope = 20.0;            // steeper lines (near-vertical) are dropped
};

struct FusedWindow {
  geometry::LineList lines;           // robot frame, support-weighted, extent = union
  std::vector<unsigned> source_mask;  // per line: bit 0 front, bit 1 back
  geometry::PointSet points;          // robot frame, this window only
};

struct AddResult {
  std::size_t accepted = 0;
  std::vector<std::string> rejected;  // one reason per rejected line or point
  // Lines that cannot be rows, set aside without complaint: near-vertical in the robot frame
  // (across the robot), which findlines rightly returns from the plants of several rows seen
  // side by side. Not corrupt input: the robot need not stop for them.
  std::size_t dropped = 0;
};

class LineFusion {
 public:
  explicit LineFusion(FusionParams params = {});

  // Lines and points in the lidar's own frame. Non-finite values are rejected with a reason.
  AddResult add(LidarId lidar, const geometry::LineList& lines,
                const geometry::PointSet& points = {});

  // The fused set of the window; clears the window (points do not persist into the next).
  FusedWindow take();

  std::size_t pending_lines() const { return lines_.size(); }
  const FusionParams& params() const { return params_; }

  // Moves a line from a lidar frame to the robot frame; false when it becomes near-vertical,
  // which y = a x + b cannot represent.
  static bool transform(const geometry::Pose2& pose, const geometry::Line& in, double max_abs_slope,
                        geometry::Line& out);

 private:
  bool same(const geometry::Line& a, const geometry::Line& b) const;
  static void merge_into(geometry::Line& into, const geometry::Line& other);

  FusionParams params_;
  geometry::LineList lines_;
  std::vector<unsigned> masks_;
  geometry::PointSet points_;
};

}  // namespace engrais::navigation
