// Things in the field that are not plants: boxes and posts left in a lane, and people walking
// across it. The lidars see them, the scorer counts touching one as a failure, and nothing
// derives rows from them.
#pragma once

#include <cstddef>
#include <string_view>
#include <vector>

#include "engrais/geometry/types.hpp"

namespace engrais::sim {

enum class ObstacleKind { box, post, person };

const char* to_string(ObstacleKind kind);
// The CSV reader's lookup: false when `name` is no obstacle kind.
bool parse_obstacle_kind(std::string_view name, ObstacleKind& kind);

// One obstacle of the field CSV (sim/README.md, "Obstacles").
//  - post: a cylinder of `radius` at (x, y).
//  - box: an axis-aligned box `length` (along x) by `width` (along y) centred at (x, y).
//  - person: two legs of `radius` (about 0.06 m) 0.2 m apart, standing at (x, y) until t_start,
//    walking at (vx, vy) m/s until t_end, then standing again; the legs swing while walking.
// Boxes and posts are in the field from t_start to t_end (t_end <= t_start: for ever), so a test
// can have one carried away.
struct Obstacle {
  ObstacleKind kind = ObstacleKind::post;
  double x = 0.0;
  double y = 0.0;
  double radius = 0.05;
  double length = 0.0;
  double width = 0.0;
  double vx = 0.0;
  double vy = 0.0;
  double t_start = 0.0;
  double t_end = 0.0;
};

struct Circle {
  double x = 0.0, y = 0.0, r = 0.0;
};

struct Box {
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;
};

// What the obstacles occupy at one instant (world frame).
struct ObstacleShapes {
  std::vector<Circle> circles;
  std::vector<Box> boxes;
  std::vector<std::size_t> circle_owner;  // obstacle index of each circle
  std::vector<std::size_t> box_owner;
  bool empty() const { return circles.empty() && boxes.empty(); }
};

// Leg centres are this far apart across the walking direction; each swings by up to
// kStride / 2 along it, one step per kStepPeriod seconds.
inline constexpr double kLegSpacing = 0.2;
inline constexpr double kStride = 0.3;
inline constexpr double kStepPeriod = 0.8;

ObstacleShapes obstacle_shapes(const std::vector<Obstacle>& obstacles, double t);

// Where a person's body centre is at time t.
geometry::Point2 person_centre(const Obstacle& o, double t);

// The robot's footprint (body rectangle and both wheels' strips, robot frame) against the shapes:
// the index of the first obstacle it overlaps, or -1.
struct Footprint {
  double body_half_length = 0.55;
  double body_half_width = 0.2;
  double wheel_half_length = 0.22;
  double wheel_half_width = 0.075;
  double wheel_y = 0.275;
};
long touched_obstacle(const ObstacleShapes& shapes, const geometry::Pose2& pose,
                      const Footprint& footprint);

}  // namespace engrais::sim
