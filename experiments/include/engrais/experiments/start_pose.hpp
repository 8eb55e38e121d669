// Where a person puts the robot: in the first lane, off its centre and turned, up to a few metres
// before the first plants. Drawn per run from the run's seed, so a run stays reproducible.
#pragma once

#include <cstdint>
#include <string>

#include "engrais/geometry/types.hpp"
#include "engrais/sim/field.hpp"
#include "engrais/sim/robot.hpp"

namespace engrais::experiments {

struct StartBounds {
  double before = 3.0;         // m: from this far before lane 0's first plants up to them
  double yaw = 0.35;           // rad: either way from the lane's heading
  double wheel_edge = 0.35;    // m: the wheels' outer edge from the robot centre
  double wheel_margin = 0.05;  // m: kept between a wheel edge and a row line
  // A start is redrawn while a crop's stem lies within plant_clearance of a wheel's contact
  // strip (the simulated robot's, sim::wheel_reaches). Scattered plants stand inside their row
  // line, so a pose clear of the lines can still put a wheel on a plant (a crushed crop before
  // the first move).
  sim::RobotParams robot;
  double plant_clearance = 0.02;  // m
  int max_draws = 100;
};

// A start relative to lane 0 at its first plants (its centre line's point and heading there):
// `along` m along the lane (negative: before the plants), `offset` m to its left, `yaw` rad.
struct StartPose {
  double along = 0.0;
  double offset = 0.0;
  double yaw = 0.0;
  geometry::Pose2 pose;  // the same in the field frame
};

// The centred, aligned start at the first plants of lane 0 ((0, 0, 0) on the paper fields).
StartPose nominal_start(const sim::Field& field);

// The field-frame pose of a start relative to lane 0.
StartPose start_pose_in(const sim::Field& field, double along, double offset, double yaw);

// Largest |offset| with both wheels clear of lane 0's rows: width / 2 - (wheel_edge +
// wheel_margin), 0.40 m less than half the row spacing by default; never negative.
double max_start_offset(const sim::Field& field, const StartBounds& bounds = {});

// along uniform in [-before, 0], offset in [-max, +max], yaw in [-yaw, +yaw], from a generator
// seeded by the run's seed and the field's name (two fields with the same run seed get different
// starts); drawn again from the same generator while a wheel would stand on a crop (max_draws at
// most, then the last draw).
StartPose draw_start_pose(const sim::Field& field, std::uint64_t seed,
                          const StartBounds& bounds = {});

// Whether a crop's stem lies within bounds.plant_clearance of a wheel's contact strip at `pose`.
bool wheel_on_a_crop(const sim::Field& field, const geometry::Pose2& pose,
                     const StartBounds& bounds = {});

}  // namespace engrais::experiments
