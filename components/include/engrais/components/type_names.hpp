// The type names of the navigation components, declared once: their registrations use them, and
// so do the front ends that edit a graph they compose (engrais-sim puts the algorithm into the
// line finders, the lane count into the FSM, and replaces the navigation with a script;
// engrais-calibrate finds the selector and adds the mount calibration).
#pragma once

namespace engrais::components::type_names {

inline constexpr char kFindlines[] = "engrais::Findlines";
inline constexpr char kRowSelector[] = "engrais::RowSelector";
inline constexpr char kFuzzyController[] = "engrais::FuzzyController";
inline constexpr char kRowFsm[] = "engrais::RowFsm";
inline constexpr char kMountCalibration[] = "engrais::MountCalibration";

}  // namespace engrais::components::type_names
