#include "engrais/sim/profile.hpp"

#include <stdexcept>

namespace engrais::sim {

namespace {

// The Ez-Wheel's speed unit, both for commands and for the speed it reports: 0.1 km/h.
constexpr double kEzWheelSpeedUnit = 0.1 / 3.6;  // m/s

void apply_realistic(SimulationParams& p) {
  RobotParams& r = p.robot;
  // A light robot rolling on worked soil without pulling anything slips by a few percent; the
  // slip wanders with the soil under each wheel, metre by metre at field speed, so it is a slow
  // process, not a per-step jitter (which would average out within a wheel turn).
  r.slip_mean = 0.03;
  r.slip_sigma = 0.02;
  r.slip_correlation_time = 1.0;
  // The motor bridge sends speeds in the wheel's unit, and the wheel's speed loop holds each one
  // to about 2 cm/s under a changing load.
  r.command_resolution = kEzWheelSpeedUnit;
  r.command_noise_sigma = 0.02;
  r.odometry_resolution = kEzWheelSpeedUnit;
  // The TiM5xx's typical statistical range error is 20 mm (1 sigma); a thin stem hit at its edge
  // returns too little light for an echo now and then.
  for (LidarParams& l : p.lidars) {
    l.noise_sigma = 0.02;
    l.dropout_probability = 0.02;
  }
  // Navigation does not calibrate its lidar mounts yet, so the drawn mount error is 0 unless a
  // graph asks for one.
  p.mount_error = {};
}

void apply_perfect(SimulationParams& p) {
  p.robot.slip_mean = 0.0;
  p.robot.slip_sigma = 0.0;
  p.robot.slip_correlation_time = 0.0;
  p.robot.command_resolution = 0.0;
  p.robot.command_noise_sigma = 0.0;
  p.robot.odometry_resolution = 0.0;
  // The range noise stays: every published result and closed-loop test was made with it.
  for (LidarParams& l : p.lidars) {
    l.noise_sigma = 0.01;
    l.dropout_probability = 0.0;
  }
  p.mount_error = {};
}

}  // namespace

std::vector<std::string> profile_names() {
  return {"realistic", "perfect"};
}

void apply_profile(std::string_view name, SimulationParams& params) {
  if (name == "realistic") {
    apply_realistic(params);
  } else if (name == "perfect") {
    apply_perfect(params);
  } else {
    throw std::invalid_argument("unknown simulation profile '" + std::string(name) +
                                "' (known: realistic, perfect)");
  }
}

}  // namespace engrais::sim
