// Plain value types shared by the navigation pieces (fusion, selector, controller, FSM).
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engrais/geometry/types.hpp"

namespace engrais::navigation {

// Which planar lidar a message comes from.
enum class LidarId { Front = 0, Back = 1 };

// Rim speeds of the two drive wheels, m/s, positive = forward.
struct WheelCommand {
  double left = 0.0;
  double right = 0.0;
};

// Measured wheel rim speeds (odometry), m/s; optional input of the stop states.
struct WheelSpeeds {
  double left = 0.0;
  double right = 0.0;
};

enum class TrackStatus { Initialising, Tracking, Lost };

// "initialising", "tracking", "lost", as logs and the live view print them; track_status_named
// is its inverse, nullopt for a name that is no status.
const char* to_string(TrackStatus s);
std::optional<TrackStatus> track_status_named(std::string_view name);

// One slot of the selection. `found`: matched to a fused line this cycle. `line.predicted`:
// computed this cycle from the row spacing and the found lines. Neither: held over from an
// earlier cycle because nothing matched now (its extents are stale).
struct SelectedLine {
  geometry::Line line;
  bool found = false;
};

// The lane-relative estimate (lane_estimator.hpp) as the rest of navigation sees it.
struct LaneState {
  bool valid = false;         // false until the first measurement (and after reset)
  double centre = 0.0;        // m, the lane centre line's perpendicular offset, > 0 when it is left
  double angle = 0.0;         // rad, the rows' direction in the robot frame
  double centre_sigma = 0.0;  // m, one standard deviation
  double angle_sigma = 0.0;   // rad
  double along = 0.0;         // m driven along the rows since the estimate started
  double unobserved = 0.0;    // m driven since the last accepted measurement
};

// The selector's output: N slots indexed left to right (decreasing intercept); slots N/2-1
// and N/2 are the rows on either side of the robot.
struct Selection {
  std::vector<SelectedLine> lines;
  double row_spacing = 0.0;  // perpendicular distance between adjacent rows, m (0 until known)
  TrackStatus status = TrackStatus::Initialising;
  std::size_t found_count = 0;
  std::size_t init_samples = 0;   // initialisation samples gathered so far
  std::size_t missed_cycles = 0;  // consecutive cycles without any match
  LaneState estimate;             // the lane estimate after this period's rows
  std::string note;               // while initialising: what is seen and why no lane yet
  // While initialising: the direction (rad, robot frame) of the rows in view, the
  // support-weighted median of the lines within the heading limit; NaN when none is seen.
  double init_heading = std::numeric_limits<double>::quiet_NaN();
  // Lanes toward +y (> 0) the robot has moved since the selection started: the slots and the
  // estimate are re-indexed whenever the robot crosses into another lane.
  long lane_index = 0;
  // Lidar values (lines, points) of this period that were rejected as corrupt or stale: the
  // sensors or the line finder are misbehaving, so nothing should move on what little is left.
  std::size_t rejected_inputs = 0;

  bool has_found() const { return found_count > 0; }
};

}  // namespace engrais::navigation
