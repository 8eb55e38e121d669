#include "engrais/experiments/start_pose.hpp"

#include "engrais/sim/scoring.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace engrais::experiments {
namespace {

// FNV-1a: a name hash that does not depend on the standard library's std::hash.
std::uint64_t name_hash(const std::string& name) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const unsigned char c : name) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace

StartPose start_pose_in(const sim::Field& field, double along, double offset, double yaw) {
  const sim::LaneLine lane = field.layout.lane(0);
  const double x0 = lane.x_start;
  const double heading = lane.centre.heading_at(x0 + 1e-3);
  const double c = std::cos(heading), s = std::sin(heading);
  const double y0 = lane.centre.y_at(x0);
  StartPose p{along, offset, yaw, {}};
  p.pose = {x0 + along * c - offset * s, y0 + along * s + offset * c, heading + yaw};
  return p;
}

StartPose nominal_start(const sim::Field& field) {
  return start_pose_in(field, 0.0, 0.0, 0.0);
}

double max_start_offset(const sim::Field& field, const StartBounds& bounds) {
  const double width = field.layout.lane_width(0, field.layout.lane(0).x_start);
  return std::max(0.0, 0.5 * width - (bounds.wheel_edge + bounds.wheel_margin));
}

StartPose draw_start_pose(const sim::Field& field, std::uint64_t seed, const StartBounds& bounds) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(name_hash(field.name)), 0x53544152U};
  std::mt19937_64 rng(seq);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  const double m = max_start_offset(field, bounds);
  StartPose pose;
  for (int draw = 0; draw < std::max(bounds.max_draws, 1); ++draw) {
    const double along = uniform(-bounds.before, 0.0);
    const double offset = uniform(-m, m);
    const double yaw = uniform(-bounds.yaw, bounds.yaw);
    pose = start_pose_in(field, along, offset, yaw);
    if (!wheel_on_a_crop(field, pose.pose, bounds)) break;
  }
  return pose;
}

bool wheel_on_a_crop(const sim::Field& field, const geometry::Pose2& pose,
                     const StartBounds& bounds) {
  return std::any_of(field.plants.begin(), field.plants.end(), [&](const sim::Plant& p) {
    return p.kind == sim::PlantKind::crop &&
           sim::wheel_reaches(bounds.robot, pose, p.x, p.y, p.radius, bounds.plant_clearance);
  });
}

}  // namespace engrais::experiments
