// The enumerated fields of the navigation messages and the navigation library's enums: a
// NavState's state is a navigation::FsmState, a RowSelection's status a navigation::TrackStatus,
// each carried as the integer of its IDL constant (idl/engrais_msgs.idl). The names ("Forward",
// "tracking") are the navigation library's to_string and *_named, so that logs, run outputs and
// the live view print what they printed when the fields were strings.
#pragma once

#include <cstdint>
#include <optional>

#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/navigation/fsm.hpp"
#include "engrais/navigation/types.hpp"

namespace engrais::components {

namespace nav_state = engrais_msgs::msg::NavState_Constants;
namespace track_status = engrais_msgs::msg::RowSelection_Constants;

// The IDL's constants are the enums' values, so a value converts by a cast.
#define ENGRAIS_SAME_VALUE(constant, value) \
  static_assert(constant == static_cast<std::uint8_t>(value), #constant " differs from " #value)
ENGRAIS_SAME_VALUE(nav_state::INITIAL, navigation::FsmState::Initial);
ENGRAIS_SAME_VALUE(nav_state::ENTRY_TURN, navigation::FsmState::EntryTurn);
ENGRAIS_SAME_VALUE(nav_state::ENTRY_DRIVE, navigation::FsmState::EntryDrive);
ENGRAIS_SAME_VALUE(nav_state::ENTRY_BACK, navigation::FsmState::EntryBack);
ENGRAIS_SAME_VALUE(nav_state::FORWARD, navigation::FsmState::Forward);
ENGRAIS_SAME_VALUE(nav_state::BACKWARD, navigation::FsmState::Backward);
ENGRAIS_SAME_VALUE(nav_state::LINEAR_STOP, navigation::FsmState::LinearStop);
ENGRAIS_SAME_VALUE(nav_state::ANGULAR_STOP, navigation::FsmState::AngularStop);
ENGRAIS_SAME_VALUE(nav_state::LEFT_TURN_BEGIN, navigation::FsmState::LeftTurnBegin);
ENGRAIS_SAME_VALUE(nav_state::LEFT_TURN_MID, navigation::FsmState::LeftTurnMid);
ENGRAIS_SAME_VALUE(nav_state::LEFT_TURN_MERGE, navigation::FsmState::LeftTurnMerge);
ENGRAIS_SAME_VALUE(nav_state::RIGHT_TURN_BEGIN, navigation::FsmState::RightTurnBegin);
ENGRAIS_SAME_VALUE(nav_state::RIGHT_TURN_MID, navigation::FsmState::RightTurnMid);
ENGRAIS_SAME_VALUE(nav_state::RIGHT_TURN_MERGE, navigation::FsmState::RightTurnMerge);
ENGRAIS_SAME_VALUE(nav_state::END, navigation::FsmState::End);
ENGRAIS_SAME_VALUE(nav_state::LOST, navigation::FsmState::Lost);
ENGRAIS_SAME_VALUE(track_status::INITIALISING, navigation::TrackStatus::Initialising);
ENGRAIS_SAME_VALUE(track_status::TRACKING, navigation::TrackStatus::Tracking);
ENGRAIS_SAME_VALUE(track_status::LOST, navigation::TrackStatus::Lost);
#undef ENGRAIS_SAME_VALUE

inline std::uint8_t to_message(navigation::FsmState s) {
  return static_cast<std::uint8_t>(s);
}
inline std::uint8_t to_message(navigation::TrackStatus s) {
  return static_cast<std::uint8_t>(s);
}

// nullopt for a value that is no state or status (a corrupt or foreign message).
inline std::optional<navigation::FsmState> fsm_state_of(std::uint8_t value) {
  if (value > nav_state::LOST) return std::nullopt;
  return static_cast<navigation::FsmState>(value);
}
inline std::optional<navigation::TrackStatus> track_status_of(std::uint8_t value) {
  if (value > track_status::LOST) return std::nullopt;
  return static_cast<navigation::TrackStatus>(value);
}

// The names a message's value prints as; "Unknown"/"unknown" for a value that is none.
inline const char* nav_state_name(std::uint8_t value) {
  return navigation::to_string(static_cast<navigation::FsmState>(value));
}
inline const char* track_status_name(std::uint8_t value) {
  return navigation::to_string(static_cast<navigation::TrackStatus>(value));
}

}  // namespace engrais::components
