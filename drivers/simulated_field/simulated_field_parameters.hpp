// engrais::SimulatedField's parameter table: the field, the world's profile and every value of
// sim::SimulationParams (physics, robot, lidars, mount errors), which the graph may each give.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "engrais/composition/parameter_table.hpp"
#include "engrais/sim/simulation.hpp"

namespace engrais::drivers {

struct SimulatedFieldSettings {
  std::string field;
  std::string fields_dir;  // empty: launch_cfg/fields of the data folder
  // Applied before the robot, lidar and mount error blocks, which then override its values one
  // by one.
  std::string profile = "realistic";
  std::optional<std::uint64_t> seed;  // absent: the graph's seed
  sim::SimulationParams simulation;   // with the default profile's imperfections
  double command_timeout = 0.0;
  double truth_rate = 50.0;

  SimulatedFieldSettings();
};

const composition::ParameterTable<SimulatedFieldSettings>& simulated_field_table();

}  // namespace engrais::drivers
