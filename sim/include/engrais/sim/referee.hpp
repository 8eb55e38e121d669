// A run judged from the true pose alone: crushed crops, lanes driven and the in-lane MSE (the
// Scorer), the obstacles touched, and the true-pose log at the trajectory rate. It needs nothing
// of the simulation but one true pose per physics step, so that what simulates a run (sensors,
// actuators, truth) and what scores it stay apart: the simulated field publishes its true poses,
// and engrais::SimReferee feeds them to a Referee.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "engrais/geometry/types.hpp"
#include "engrais/sim/field.hpp"
#include "engrais/sim/obstacles.hpp"
#include "engrais/sim/plant_index.hpp"
#include "engrais/sim/robot.hpp"
#include "engrais/sim/run_outputs.hpp"
#include "engrais/sim/scoring.hpp"

namespace engrais::sim {

class ScriptedDriver;
class Simulation;

struct RefereeParams {
  // Only the sizes matter here (wheels, track, body): what a wheel crushes, what the body touches.
  RobotParams robot;
  ScoringParams scoring;
  double trajectory_rate_hz = 20.0;  // the true-pose log
  // false: trajectory() stays empty and a caller takes each sample as it comes
  // (trajectory_fired()), so that a run of any length holds no growing log.
  bool keep_trajectory = true;
};

class Referee {
 public:
  // Throws std::invalid_argument naming RefereeParams' field for a non-positive trajectory rate.
  Referee(Field field, RefereeParams params);
  // On a field shared with others (load_shared_field), which it keeps alive.
  Referee(std::shared_ptr<const Field> field, RefereeParams params);
  // The scorer points into the plant index, so a Referee stays where it was built.
  Referee(const Referee&) = delete;
  Referee& operator=(const Referee&) = delete;

  // The true pose at simulated time t, once per physics step in time order; the first one is the
  // start pose (scored, logged, but no obstacle can be touched before the robot moves).
  void observe(double t, const geometry::Pose2& pose);
  bool started() const { return started_; }
  double time() const { return time_; }  // of the latest pose observed

  // The scorer's, with the obstacle contacts: touching one fails the run.
  Score score() const;
  // Every sample so far, unless keep_trajectory is false.
  const std::vector<TrajectorySample>& trajectory() const { return trajectory_; }
  // Whether the last observe() took a trajectory sample; the latest one.
  bool trajectory_fired() const { return sample_fired_; }
  const TrajectorySample& last_trajectory_sample() const { return last_sample_; }
  const Field& field() const { return *field_; }

 private:
  std::shared_ptr<const Field> field_;
  RefereeParams params_;
  PlantIndex index_;
  Scorer scorer_;
  Footprint footprint_;
  std::vector<ObstacleContact> contacts_;
  std::vector<bool> touched_;
  std::vector<TrajectorySample> trajectory_;
  TrajectorySample last_sample_;
  bool sample_fired_ = false;
  std::uint64_t samples_done_ = 0;
  bool started_ = false;
  double time_ = 0.0;
};

// Simulation::run with a referee watching: the start pose first (unless it has seen one), then
// every step's.
void run_refereed(Simulation& simulation, const ScriptedDriver& driver, double t_end,
                  Referee& referee);

}  // namespace engrais::sim
