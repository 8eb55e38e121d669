#include "engrais/sim/obstacles.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace engrais::sim {

const char* to_string(ObstacleKind kind) {
  switch (kind) {
    case ObstacleKind::box:
      return "box";
    case ObstacleKind::post:
      return "post";
    case ObstacleKind::person:
      return "person";
  }
  return "unknown";
}

bool parse_obstacle_kind(std::string_view name, ObstacleKind& kind) {
  for (const ObstacleKind k : {ObstacleKind::box, ObstacleKind::post, ObstacleKind::person}) {
    if (name == to_string(k)) {
      kind = k;
      return true;
    }
  }
  return false;
}

namespace {

bool present(const Obstacle& o, double t) {
  if (o.kind == ObstacleKind::person) return true;
  if (t < o.t_start) return false;
  return o.t_end <= o.t_start || t < o.t_end;
}

double walked(const Obstacle& o, double t) {
  if (!(o.t_end > o.t_start)) return 0.0;
  return std::clamp(t, o.t_start, o.t_end) - o.t_start;
}

}  // namespace

geometry::Point2 person_centre(const Obstacle& o, double t) {
  const double s = walked(o, t);
  return {o.x + o.vx * s, o.y + o.vy * s};
}

ObstacleShapes obstacle_shapes(const std::vector<Obstacle>& obstacles, double t) {
  ObstacleShapes out;
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const Obstacle& o = obstacles[i];
    if (!present(o, t)) continue;
    switch (o.kind) {
      case ObstacleKind::post:
        out.circles.push_back({o.x, o.y, o.radius});
        out.circle_owner.push_back(i);
        break;
      case ObstacleKind::box:
        out.boxes.push_back(
            {o.x - 0.5 * o.length, o.x + 0.5 * o.length, o.y - 0.5 * o.width, o.y + 0.5 * o.width});
        out.box_owner.push_back(i);
        break;
      case ObstacleKind::person: {
        const geometry::Point2 c = person_centre(o, t);
        const double speed = std::hypot(o.vx, o.vy);
        // Facing the way the person walks (or +y when standing still).
        const double ux = speed > 0.0 ? o.vx / speed : 0.0, uy = speed > 0.0 ? o.vy / speed : 1.0;
        const bool walking = speed > 0.0 && t > o.t_start && t < o.t_end;
        const double swing =
            walking
                ? 0.5 * kStride * std::sin(2.0 * std::numbers::pi * (t - o.t_start) / kStepPeriod)
                : 0.0;
        for (const double side : {-1.0, 1.0}) {
          const double along = side * swing;
          const double across = side * 0.5 * kLegSpacing;
          out.circles.push_back(
              {c.x + ux * along - uy * across, c.y + uy * along + ux * across, o.radius});
          out.circle_owner.push_back(i);
        }
        break;
      }
    }
  }
  return out;
}

namespace {

struct RobotRect {
  double cx, cy, hl, hw;  // robot frame
};

bool circle_touches(const Circle& k, const geometry::Pose2& pose, const RobotRect& r) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double dx = k.x - pose.x, dy = k.y - pose.y;
  const double lx = c * dx + s * dy - r.cx, ly = -s * dx + c * dy - r.cy;
  const double qx = std::max(std::abs(lx) - r.hl, 0.0);
  const double qy = std::max(std::abs(ly) - r.hw, 0.0);
  return qx * qx + qy * qy < k.r * k.r;
}

// Separating axes of two rectangles: the box's (world x, y) and the robot rectangle's.
bool box_touches(const Box& b, const geometry::Pose2& pose, const RobotRect& r) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  std::array<geometry::Point2, 4> world{};
  int k = 0;
  for (const double sx : {-1.0, 1.0})
    for (const double sy : {-1.0, 1.0}) {
      const double lx = r.cx + sx * r.hl, ly = r.cy + sy * r.hw;
      world[static_cast<std::size_t>(k++)] = {pose.x + c * lx - s * ly, pose.y + s * lx + c * ly};
    }
  double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
  for (const auto& p : world) {
    x_lo = std::min(x_lo, p.x), x_hi = std::max(x_hi, p.x);
    y_lo = std::min(y_lo, p.y), y_hi = std::max(y_hi, p.y);
  }
  if (x_hi < b.x_min || x_lo > b.x_max || y_hi < b.y_min || y_lo > b.y_max) return false;
  const std::array<geometry::Point2, 4> corners{
      geometry::Point2{b.x_min, b.y_min}, geometry::Point2{b.x_min, b.y_max},
      geometry::Point2{b.x_max, b.y_min}, geometry::Point2{b.x_max, b.y_max}};
  double u_lo = 1e300, u_hi = -1e300, v_lo = 1e300, v_hi = -1e300;
  for (const auto& p : corners) {
    const double dx = p.x - pose.x, dy = p.y - pose.y;
    const double u = c * dx + s * dy, v = -s * dx + c * dy;
    u_lo = std::min(u_lo, u), u_hi = std::max(u_hi, u);
    v_lo = std::min(v_lo, v), v_hi = std::max(v_hi, v);
  }
  return !(u_hi < r.cx - r.hl || u_lo > r.cx + r.hl || v_hi < r.cy - r.hw || v_lo > r.cy + r.hw);
}

}  // namespace

long touched_obstacle(const ObstacleShapes& shapes, const geometry::Pose2& pose,
                      const Footprint& f) {
  const std::array<RobotRect, 3> parts{
      RobotRect{0.0, 0.0, f.body_half_length, f.body_half_width},
      RobotRect{0.0, f.wheel_y, f.wheel_half_length, f.wheel_half_width},
      RobotRect{0.0, -f.wheel_y, f.wheel_half_length, f.wheel_half_width}};
  for (std::size_t i = 0; i < shapes.circles.size(); ++i)
    for (const auto& part : parts)
      if (circle_touches(shapes.circles[i], pose, part))
        return static_cast<long>(shapes.circle_owner[i]);
  for (std::size_t i = 0; i < shapes.boxes.size(); ++i)
    for (const auto& part : parts)
      if (box_touches(shapes.boxes[i], pose, part)) return static_cast<long>(shapes.box_owner[i]);
  return -1;
}

}  // namespace engrais::sim
