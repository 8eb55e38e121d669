// The type names of the simulation's components, declared once: their registrations use them,
// and so does engrais-sim, which sets the field, the referee's outputs and a scripted drive in
// the graph it composes.
#pragma once

namespace engrais::drivers::type_names {

inline constexpr char kSimulatedField[] = "engrais::SimulatedField";
inline constexpr char kSimReferee[] = "engrais::SimReferee";
inline constexpr char kScriptedDrive[] = "engrais::ScriptedDrive";

}  // namespace engrais::drivers::type_names
