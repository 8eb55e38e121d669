// Named worlds for the simulation: how far the robot and its sensors depart from ideal ones.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engrais/sim/simulation.hpp"

namespace engrais::sim {

// "realistic" (slip, command noise and rounding, odometry rounding, the TiM's range noise and
// dropped returns) and "perfect" (none of them but a 1 cm range noise); sim/README.md gives each
// value and why it has it.
std::vector<std::string> profile_names();

// Sets the slip, command, odometry, range noise, dropout and mount-error parameters of `params`
// (and of each of its lidars) to the named profile's; leaves everything else as it is. Throws
// std::invalid_argument naming the profile and the known ones.
void apply_profile(std::string_view name, SimulationParams& params);

}  // namespace engrais::sim
