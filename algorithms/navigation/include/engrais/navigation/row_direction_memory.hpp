// The plants seen over the last few control periods, carried along with the robot's own motion,
// for the rows' direction before any row line is trusted. Before sparse rows one period shows a
// few plants of each row, and the profile's best direction swings by tens of degrees from one
// period to the next (at 6-7 returns per scan). Seen from a robot that moved a few centimetres,
// the same plants are the same objects, so the periods' points taken together show each row
// as more plants in its band while weeds stay scattered: a steadier direction than any one
// period, and the bands that tell a row's plant from a weed in the path.
#pragma once

#include <deque>

#include "engrais/geometry/types.hpp"
#include "engrais/navigation/odometry.hpp"
#include "engrais/navigation/row_direction.hpp"

namespace engrais::navigation {

struct RowDirectionMemoryParams {
  // Periods older than this are forgotten: long enough to see a sparse row's plants from a
  // few places, short enough that the wheels' slip, which odometry cannot see, has not yet
  // turned the old points away from where they were (a few milliradians per second).
  double duration = 2.0;  // s
};

class RowDirectionMemory {
 public:
  explicit RowDirectionMemory(RowDirectionMemoryParams params = {});

  // This period's points (robot frame, at `time`), after the robot moved by `motion` since
  // the previous update. An invalid motion forgets what was seen before: it cannot be carried.
  void update(double time, const Motion& motion, const geometry::PointSet& points,
              double object_cell);

  // The remembered points as objects (one per cell), in the robot frame of the last update.
  const geometry::PointSet& objects() const { return objects_; }
  void reset();

 private:
  struct Period {
    double time = 0.0;
    geometry::PointSet points;  // robot frame of the last update
  };
  RowDirectionMemoryParams params_;
  std::deque<Period> periods_;
  geometry::PointSet objects_;
};

}  // namespace engrais::navigation
