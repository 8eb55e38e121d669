// The navigation messages' enumerated fields: a NavState's state and a RowSelection's status are
// integers (the IDL's constants) whose names are the navigation library's, one name per value
// either way; a name given as a parameter (the referee's end_states) that names no state is an
// error naming its key.
#include <gtest/gtest.h>

#include <string>

#include "engrais/components/navigation_values.hpp"
#include "engrais/navigation/fsm.hpp"
#include "engrais/navigation/types.hpp"
#include "error_of.hpp"
#include "support/component_rig.hpp"

namespace engrais {
namespace {

using navigation::FsmState;
using navigation::TrackStatus;

TEST(FsmStateNames, EveryStateRoundTripsThroughItsName) {
  for (int i = 0; i <= static_cast<int>(FsmState::Lost); ++i) {
    const auto s = static_cast<FsmState>(i);
    SCOPED_TRACE(navigation::to_string(s));
    ASSERT_EQ(navigation::fsm_state_named(navigation::to_string(s)), s);
    // Through the message: value, then name, then value again.
    const std::uint8_t value = components::to_message(s);
    EXPECT_EQ(components::fsm_state_of(value), s);
    EXPECT_STREQ(components::nav_state_name(value), navigation::to_string(s));
  }
  EXPECT_STREQ(components::nav_state_name(components::nav_state::FORWARD), "Forward");
  EXPECT_STREQ(components::nav_state_name(components::nav_state::LEFT_TURN_MID), "LeftTurnMid");
  EXPECT_STREQ(components::nav_state_name(components::nav_state::END), "End");
  EXPECT_EQ(navigation::fsm_state_named("Nope"), std::nullopt);
  EXPECT_EQ(navigation::fsm_state_named("forward"), std::nullopt);  // names are exact
  EXPECT_EQ(components::fsm_state_of(components::nav_state::LOST + 1), std::nullopt);
  EXPECT_STREQ(components::nav_state_name(200), "Unknown");
}

TEST(TrackStatusNames, EveryStatusRoundTripsThroughItsName) {
  for (TrackStatus s : {TrackStatus::Initialising, TrackStatus::Tracking, TrackStatus::Lost}) {
    SCOPED_TRACE(navigation::to_string(s));
    ASSERT_EQ(navigation::track_status_named(navigation::to_string(s)), s);
    const std::uint8_t value = components::to_message(s);
    EXPECT_EQ(components::track_status_of(value), s);
    EXPECT_STREQ(components::track_status_name(value), navigation::to_string(s));
  }
  EXPECT_STREQ(components::track_status_name(components::track_status::TRACKING), "tracking");
  EXPECT_EQ(navigation::track_status_named("Tracking"), std::nullopt);
  EXPECT_EQ(components::track_status_of(components::track_status::LOST + 1), std::nullopt);
  EXPECT_STREQ(components::track_status_name(7), "unknown");
}

TEST(SimRefereeEndStates, AnUnknownStateNameIsAnErrorNamingTheKey) {
  testing::ComponentRig rig;
  const std::string what = composition::test_support::error_of(
      [&] { rig.make("engrais::SimReferee", "referee", "{end_states: [End, Nope]}"); });
  EXPECT_NE(what.find("test.yaml:1:"), std::string::npos) << what;
  EXPECT_NE(what.find("parameter 'end_states': 'Nope' is no navigation state (Initial, "),
            std::string::npos)
      << what;
  EXPECT_NE(what.find("End, Lost)"), std::string::npos) << what;
  // Known names build the referee.
  testing::ComponentRig ok;
  EXPECT_NO_THROW(ok.make("engrais::SimReferee", "referee", "{end_states: [LeftTurnBegin, End]}"));
}

}  // namespace
}  // namespace engrais
