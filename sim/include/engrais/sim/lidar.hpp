// A planar lidar traced against the plant stems, producing ROS-LaserScan-shaped output.
#pragma once

#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "engrais/geometry/types.hpp"
#include "engrais/sim/obstacles.hpp"
#include "engrais/sim/plant_index.hpp"

namespace engrais::sim {

// Every mounting and sensor parameter; the graph file fills it. Defaults are the front SICK of
// the original robot.
struct LidarParams {
  std::string frame_id = "sick_front_link";
  geometry::Pose2 mount{0.50, 0.0, 0.0};  // sensor pose in the robot (body centre) frame
  double angle_min = -std::numbers::pi / 2.0;
  double angle_max = std::numbers::pi / 2.0;
  int beam_count = 360;  // increment = (angle_max - angle_min) / (beam_count - 1)
  double range_min = 0.1;
  double range_max = 4.0;
  double rate_hz = 40.0;
  double noise_sigma = 0.01;  // Gaussian range noise on every return; 0 disables it
  // Chance that a return goes missing (reported as +inf, as the TiM reports a beam without
  // echo); each return independently. 0 disables it.
  double dropout_probability = 0.0;
};

LidarParams front_lidar_params();
LidarParams back_lidar_params();  // x = -0.50 m, yaw = pi, frame sick_back_link

// Field for field like sensor_msgs/LaserScan (header as stamp + frame_id).
struct LaserScan {
  double stamp = 0.0;  // simulated time, s
  std::string frame_id;
  float angle_min = 0.0F;
  float angle_max = 0.0F;
  float angle_increment = 0.0F;
  float time_increment = 0.0F;  // 0: every beam is traced at the same instant
  float scan_time = 0.0F;       // 1 / rate
  float range_min = 0.0F;
  float range_max = 0.0F;
  std::vector<float> ranges;       // +inf where a beam has no return within range_max
  std::vector<float> intensities;  // all 0 (the plants have no reflectivity model)
};

// Not thread-safe (it keeps a scratch buffer); use one Lidar per thread.
class Lidar {
 public:
  explicit Lidar(LidarParams params);  // throws std::invalid_argument naming the bad parameter

  const LidarParams& params() const { return params_; }
  double angle_increment() const { return increment_; }

  // Traces every beam from the sensor at `robot` (world pose of the body centre). Noise is drawn
  // from `rng` when it is non-null and noise_sigma > 0, dropped returns from `dropouts` when it
  // is non-null and dropout_probability > 0 (their own engine, so that the noise stays the same
  // whatever the dropout rate). `out` is reused without reallocating.
  // `obstacles`, when given, are traced as well (and occlude the plants behind them).
  void scan(const PlantIndex& plants, const geometry::Pose2& robot, double stamp,
            std::mt19937_64* rng, LaserScan& out, std::mt19937_64* dropouts = nullptr,
            const ObstacleShapes* obstacles = nullptr);

 private:
  // Lidar-frame circle centre (lx, ly), radius r: the nearest hit of each beam it covers.
  void trace_circle(double lx, double ly, double r);
  void trace_box(const Box& box, const geometry::Point2& origin, double yaw);

  LidarParams params_;
  double increment_ = 0.0;
  std::vector<double> cos_, sin_;
  std::vector<double> best_;
  std::vector<std::size_t> candidates_;
};

}  // namespace engrais::sim
