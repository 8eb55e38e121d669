// Fixed-rate stepping of the robot and the lidars on one field: sensors, actuators and the true
// pose. Scoring and the true-pose log are the Referee's (referee.hpp), fed the true poses.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#include "engrais/sim/field.hpp"
#include "engrais/sim/lidar.hpp"
#include "engrais/sim/obstacles.hpp"
#include "engrais/sim/plant_index.hpp"
#include "engrais/sim/robot.hpp"
#include "engrais/sim/scripted_driver.hpp"

namespace engrais::sim {

// Each lidar's true mount differs from its nominal one by a draw, uniform in +-offset (m, along x
// and y independently) and +-yaw (rad): the brackets of a real robot are never where the drawing
// puts them. 0 (the default) keeps the nominal mounts.
struct MountError {
  double offset = 0.0;
  double yaw = 0.0;
};

struct SimulationParams {
  double physics_rate_hz = 200.0;  // >= 200
  RobotParams robot;
  std::vector<LidarParams> lidars{front_lidar_params(), back_lidar_params()};
  MountError mount_error;
  // Both wheels' measured speeds are sampled at this rate, the Ez-Wheel bridge's polling rate.
  double wheel_status_rate_hz = 4.0;
  geometry::Pose2 start{};  // the original spawns every world at (0, 0, 0)
  // Command noise, slip, each lidar's noise and dropouts and the mount errors each get their own
  // engine drawn from this one, so that enabling one leaves the others' draws unchanged.
  std::uint64_t seed = 0;
};

class Simulation {
 public:
  // Throws std::invalid_argument for a rate below 200 Hz or bad lidar/robot parameters.
  Simulation(Field field, SimulationParams params);
  // On a field shared with others (load_shared_field), which it keeps alive.
  Simulation(std::shared_ptr<const Field> field, SimulationParams params);
  // The lidars read the plant index it holds, so a Simulation stays where it was built.
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  void set_command(const WheelSpeeds& command);
  // One physics step; afterwards fired() lists the lidars whose scan(i) is new, and
  // wheel_status_fired() says whether wheel_status() is new.
  void step();
  // Steps until time() >= t_end, feeding the driver's command before each step and calling
  // after_step (if any) after each.
  void run(const ScriptedDriver& driver, double t_end,
           const std::function<void(const Simulation&)>& after_step = {});

  double time() const { return static_cast<double>(tick_) * dt_; }
  const geometry::Pose2& pose() const { return robot_.pose(); }
  const std::vector<std::size_t>& fired() const { return fired_; }
  const LaserScan& scan(std::size_t lidar) const { return scans_.at(lidar); }
  bool wheel_status_fired() const { return status_fired_; }
  // The wheels' measured rim speeds at the last status sample (quantised, slip not included).
  const WheelSpeeds& wheel_status() const { return status_; }
  // The lidars' true mounts, mount errors included.
  const LidarParams& lidar(std::size_t i) const { return lidars_.at(i).params(); }
  std::size_t lidar_count() const { return lidars_.size(); }
  // What the obstacles occupy now (empty without obstacles).
  const ObstacleShapes& obstacle_shapes() const { return shapes_; }
  const Field& field() const { return *field_; }
  const DiffDriveRobot& robot() const { return robot_; }

 private:
  std::shared_ptr<const Field> field_;
  SimulationParams params_;
  PlantIndex index_;
  DiffDriveRobot robot_;
  std::vector<Lidar> lidars_;
  std::vector<LaserScan> scans_;
  std::vector<std::uint64_t> scans_done_;
  std::vector<std::mt19937_64> lidar_rngs_;
  std::mt19937_64 robot_rng_;
  std::mt19937_64 slip_rng_;
  std::vector<std::mt19937_64> dropout_rngs_;
  WheelSpeeds status_;
  std::uint64_t statuses_done_ = 0;
  bool status_fired_ = false;
  std::vector<std::size_t> fired_;
  ObstacleShapes shapes_;
  std::uint64_t tick_ = 0;
  double dt_ = 0.005;
};

}  // namespace engrais::sim
