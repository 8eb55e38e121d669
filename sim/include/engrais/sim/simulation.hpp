// Fixed-rate stepping of robot, lidars, scoring and trajectory logging on one field.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "engrais/sim/field.hpp"
#include "engrais/sim/lidar.hpp"
#include "engrais/sim/plant_index.hpp"
#include "engrais/sim/robot.hpp"
#include "engrais/sim/run_outputs.hpp"
#include "engrais/sim/scoring.hpp"
#include "engrais/sim/scripted_driver.hpp"

namespace engrais::sim {

struct SimulationParams {
  double physics_rate_hz = 200.0;    // >= 200
  double trajectory_rate_hz = 20.0;  // true-pose log
  RobotParams robot;
  std::vector<LidarParams> lidars{front_lidar_params(), back_lidar_params()};
  geometry::Pose2 start{};  // the original spawns every world at (0, 0, 0)
  ScoringParams scoring;
  std::uint64_t seed = 0;  // robot and each lidar get their own engine drawn from this one
};

class Simulation {
 public:
  // Throws std::invalid_argument for a rate below 200 Hz or bad lidar/robot parameters.
  Simulation(Field field, SimulationParams params);
  // The scorer points into the plant index, so a Simulation stays where it was built.
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  void set_command(const WheelSpeeds& command);
  // One physics step; afterwards fired() lists the lidars whose scan(i) is new.
  void step();
  // Steps until time() >= t_end, feeding the driver's command before each step.
  void run(const ScriptedDriver& driver, double t_end);

  double time() const { return static_cast<double>(tick_) * dt_; }
  const geometry::Pose2& pose() const { return robot_.pose(); }
  const std::vector<std::size_t>& fired() const { return fired_; }
  const LaserScan& scan(std::size_t lidar) const { return scans_.at(lidar); }
  std::size_t lidar_count() const { return lidars_.size(); }
  const std::vector<TrajectorySample>& trajectory() const { return trajectory_; }
  Score score() const { return scorer_.score(); }
  const Field& field() const { return field_; }
  const DiffDriveRobot& robot() const { return robot_; }

 private:
  Field field_;
  SimulationParams params_;
  PlantIndex index_;
  DiffDriveRobot robot_;
  Scorer scorer_;
  std::vector<Lidar> lidars_;
  std::vector<LaserScan> scans_;
  std::vector<std::uint64_t> scans_done_;
  std::vector<std::mt19937_64> lidar_rngs_;
  std::mt19937_64 robot_rng_;
  std::vector<std::size_t> fired_;
  std::vector<TrajectorySample> trajectory_;
  std::uint64_t tick_ = 0;
  std::uint64_t samples_done_ = 0;
  double dt_ = 0.005;
};

}  // namespace engrais::sim
