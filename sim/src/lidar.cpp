#include "engrais/sim/lidar.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace engrais::sim {

LidarParams front_lidar_params() {
  return LidarParams{};
}

LidarParams back_lidar_params() {
  LidarParams p;
  p.frame_id = "sick_back_link";
  p.mount = {-0.50, 0.0, std::numbers::pi};
  return p;
}

Lidar::Lidar(LidarParams params) : params_(std::move(params)) {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("LidarParams." + what);
  };
  if (params_.beam_count < 2) bad("beam_count must be >= 2");
  if (!(params_.angle_max > params_.angle_min)) bad("angle_max must exceed angle_min");
  if (params_.angle_max - params_.angle_min > 2.0 * std::numbers::pi + 1e-9) {
    bad("angle_max - angle_min must not exceed 2 pi");
  }
  if (!(params_.range_min >= 0.0) || !(params_.range_max > params_.range_min)) {
    bad("range_min/range_max must satisfy 0 <= range_min < range_max");
  }
  if (!(params_.rate_hz > 0.0)) bad("rate_hz must be positive");
  if (!(params_.noise_sigma >= 0.0)) bad("noise_sigma must be >= 0");
  if (!(params_.dropout_probability >= 0.0 && params_.dropout_probability <= 1.0)) {
    bad("dropout_probability must be in [0, 1]");
  }
  increment_ = (params_.angle_max - params_.angle_min) / (params_.beam_count - 1);
  const auto n = static_cast<std::size_t>(params_.beam_count);
  cos_.resize(n);
  sin_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = params_.angle_min + static_cast<double>(i) * increment_;
    cos_[i] = std::cos(a);
    sin_[i] = std::sin(a);
  }
  best_.resize(n);
}

void Lidar::trace_circle(double lx, double ly, double r) {
  const double rmin = params_.range_min, rmax = params_.range_max;
  const int last = params_.beam_count - 1;
  const double d2 = lx * lx + ly * ly;
  // A sensor inside a stem (the robot drives through plants) sees nothing from that stem, as
  // a Gazebo ray starting inside a shape does not hit its surface.
  if (d2 <= r * r) return;
  const double d = std::sqrt(d2);
  if (d - r > rmax) return;
  const double half = std::asin(r / d);
  double rel = std::atan2(ly, lx) - params_.angle_min;                         // in (-3 pi, pi]
  rel -= 2.0 * std::numbers::pi * std::floor(rel / (2.0 * std::numbers::pi));  // [0, 2 pi)
  for (const double shift : {-2.0 * std::numbers::pi, 0.0, 2.0 * std::numbers::pi}) {
    const double lo_a = rel + shift - half, hi_a = rel + shift + half;
    const int lo = std::max(0, static_cast<int>(std::ceil(lo_a / increment_ - 1e-9)));
    const int hi = std::min(last, static_cast<int>(std::floor(hi_a / increment_ + 1e-9)));
    for (int i = lo; i <= hi; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const double b = lx * cos_[u] + ly * sin_[u];
      const double disc = b * b - (d2 - r * r);
      if (disc < 0.0) continue;
      const double t = b - std::sqrt(disc);
      // Gazebo's rays start at range_min: a stem closer than that is not seen at all.
      if (t < rmin || t > rmax) continue;
      best_[u] = std::min(best_[u], t);
    }
  }
}

// Few boxes and a few hundred beams: every beam gets the slab test.
void Lidar::trace_box(const Box& box, const geometry::Point2& origin, double yaw) {
  if (origin.x >= box.x_min && origin.x <= box.x_max && origin.y >= box.y_min &&
      origin.y <= box.y_max)
    return;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double rmin = params_.range_min, rmax = params_.range_max;
  for (std::size_t i = 0; i < best_.size(); ++i) {
    const double dx = c * cos_[i] - s * sin_[i], dy = s * cos_[i] + c * sin_[i];
    double t0 = 0.0, t1 = rmax;
    bool hit = true;
    for (const auto& [o, d, lo, hi] : {std::array<double, 4>{origin.x, dx, box.x_min, box.x_max},
                                       std::array<double, 4>{origin.y, dy, box.y_min, box.y_max}}) {
      if (std::abs(d) < 1e-12) {
        if (o < lo || o > hi) hit = false;
        continue;
      }
      double a = (lo - o) / d, b = (hi - o) / d;
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
    }
    if (!hit || t0 > t1 || t0 < rmin || t0 > rmax) continue;
    best_[i] = std::min(best_[i], t0);
  }
}

void Lidar::scan(const PlantIndex& plants, const geometry::Pose2& robot, double stamp,
                 std::mt19937_64* rng, LaserScan& out, std::mt19937_64* dropouts,
                 const ObstacleShapes* obstacles) {
  const geometry::Point2 origin = robot.apply({params_.mount.x, params_.mount.y});
  const double yaw = robot.yaw + params_.mount.yaw;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double rmin = params_.range_min, rmax = params_.range_max;
  const double inf = std::numeric_limits<double>::infinity();
  std::fill(best_.begin(), best_.end(), inf);

  // Instead of testing every candidate against every beam, each plant is projected to the
  // angular interval its circle subtends (half-width asin(r/d)), and only the beams inside it
  // get the exact ray-circle test: the cost is per plant, not per plant and beam.
  plants.query(origin.x, origin.y, rmax, candidates_);
  const auto local = [&](double x, double y) {
    const double dx = x - origin.x, dy = y - origin.y;
    return geometry::Point2{c * dx + s * dy, -s * dx + c * dy};
  };
  for (const std::size_t idx : candidates_) {
    const Plant& p = plants.plants()[idx];
    const geometry::Point2 l = local(p.x, p.y);
    trace_circle(l.x, l.y, p.radius);
  }
  if (obstacles != nullptr) {
    for (const Circle& k : obstacles->circles) {
      const geometry::Point2 l = local(k.x, k.y);
      trace_circle(l.x, l.y, k.r);
    }
    for (const Box& b : obstacles->boxes) trace_box(b, origin, yaw);
  }

  out.stamp = stamp;
  out.frame_id = params_.frame_id;
  out.angle_min = static_cast<float>(params_.angle_min);
  out.angle_max = static_cast<float>(params_.angle_max);
  out.angle_increment = static_cast<float>(increment_);
  out.time_increment = 0.0F;
  out.scan_time = static_cast<float>(1.0 / params_.rate_hz);
  out.range_min = static_cast<float>(rmin);
  out.range_max = static_cast<float>(rmax);
  out.ranges.resize(best_.size());
  out.intensities.assign(best_.size(), 0.0F);
  const bool noisy = rng != nullptr && params_.noise_sigma > 0.0;
  std::normal_distribution<double> noise(0.0, noisy ? params_.noise_sigma : 1.0);
  const bool dropping = dropouts != nullptr && params_.dropout_probability > 0.0;
  std::bernoulli_distribution dropped(dropping ? params_.dropout_probability : 0.0);
  for (std::size_t i = 0; i < best_.size(); ++i) {
    double range = best_[i];
    if (noisy && range != inf) range = std::clamp(range + noise(*rng), rmin, rmax);
    if (dropping && range != inf && dropped(*dropouts)) range = inf;
    out.ranges[i] = static_cast<float>(range);
  }
}

}  // namespace engrais::sim
