#include "engrais/navigation/fsm.hpp"

#include <gtest/gtest.h>

#include "engrais/navigation/fuzzy_controller.hpp"

#include <cmath>

#include "test_helpers.hpp"

namespace nav = engrais::navigation;
using navtest::rows;
using navtest::selection;
using S = nav::FsmState;

namespace {

constexpr double kD = 1.2;  // turn exit distance: 0.8 + 1.2 / tan(40 deg) = 2.23 m

// The FSM with the fuzzy controller answering its requests, as the navigator composes them.
struct Driver {
  explicit Driver(nav::FsmParams p = {})
      : fsm(p), fuzzy(nav::FuzzyController::from_file(navtest::kFll)) {}
  nav::FsmOutput step(const nav::Selection& s,
                      const std::optional<nav::WheelSpeeds>& odo = std::nullopt,
                      const std::optional<nav::ControlInputs>& lane_inputs = std::nullopt,
                      const engrais::geometry::PointSet* points = nullptr) {
    t += 0.25;
    std::optional<nav::WheelCommand> answer;
    if (const auto ask = fsm.controller_inputs(s, lane_inputs))
      answer = fuzzy.command(ask->ratio, ask->angle);
    return fsm.step(t, s, kD, answer, odo, lane_inputs, points);
  }
  // Steps with the same (still) input until the state changes.
  nav::FsmOutput until_change(const nav::Selection& s, int max_steps = 40) {
    const S start = fsm.state();
    nav::FsmOutput out;
    for (int i = 0; i < max_steps && fsm.state() == start; ++i) out = step(s);
    return out;
  }
  nav::StateMachine fsm;
  nav::FuzzyController fuzzy;
  double t = 0.0;
};

nav::Selection lane(double x_min, double x_max, double lateral = 0.0, double angle = 0.0) {
  return selection(rows(kD, lateral, angle, x_min, x_max), kD);
}

// Drives the pattern from Initial; stops as soon as `stop_at` is reached.
void drive(Driver& d, S stop_at) {
  auto at = [&](S s) { return d.fsm.state() == s && s == stop_at; };
  auto out = d.step(lane(-3, 3));
  ASSERT_EQ(out.state, S::Forward) << out.reason;
  if (at(S::Forward)) return;
  out = d.step(lane(-3, 3, 0.05));
  EXPECT_GT(out.command.left, 0.1);
  EXPECT_GT(out.command.right, 0.1);
  for (int i = 0; i < 3; ++i) out = d.step(lane(-6, -2.5));
  ASSERT_EQ(out.state, S::LinearStop) << out.reason;
  EXPECT_NE(out.reason.find("end of row"), std::string::npos);
  EXPECT_EQ(d.until_change(lane(-6, -2.5)).state, S::LeftTurnBegin);
  if (at(S::LeftTurnBegin)) return;
  out = d.step(lane(-6, -2.5, 0.0, 0.3));
  EXPECT_GT(out.command.left, 0.0);  // clockwise spin
  EXPECT_LT(out.command.right, 0.0);
  ASSERT_EQ(d.step(lane(-6, -2.5, 0.0, 0.71)).state, S::AngularStop);
  ASSERT_EQ(d.until_change(lane(-6, -2.5, 0.0, 0.71)).state, S::LeftTurnMid);
  if (at(S::LeftTurnMid)) return;
  out = d.step(lane(-6, -2.5, 0.4, 0.71));
  EXPECT_LT(out.command.left, 0.0);  // reversing toward +y
  EXPECT_LT(out.command.right, 0.0);
  // 0.71 rad against the 0.698 planned: a slight counter-clockwise correction.
  EXPECT_GT(out.command.right, out.command.left);
  EXPECT_NEAR(out.command.left, out.command.right, 0.01);
  out = d.step(lane(-6, -2.5, 1.19, 0.71));
  ASSERT_EQ(out.state, S::LinearStop) << out.reason;
  EXPECT_NE(out.reason.find("centred in the target lane"), std::string::npos) << out.reason;
  // From here on the selection describes the new lane (as the tracker re-indexes it).
  ASSERT_EQ(d.until_change(lane(-6, -1, -0.01, 0.71)).state, S::LeftTurnMerge);
  out = d.step(lane(-6, -1, 0.0, 0.5));
  EXPECT_LT(out.command.left, 0.0);  // counter-clockwise back
  EXPECT_GT(out.command.right, 0.0);
  out = d.step(lane(-6, -1, 0.0, 0.3));
  ASSERT_EQ(out.state, S::AngularStop);
  EXPECT_EQ(out.lane, 1u);
  // The merge leaves the robot turned by 0.3 rad: it aligns with the rows before entering.
  out = d.until_change(lane(-6, -1, 0.0, 0.3));
  ASSERT_EQ(out.state, S::EntryBack) << out.reason;
  EXPECT_NE(out.reason.find("turning along them"), std::string::npos) << out.reason;
  out = d.step(lane(-6, -1, 0.0, 0.1));
  EXPECT_LT(out.command.left, 0.0);  // counter-clockwise: the rows' angle falls toward 0
  ASSERT_EQ(d.step(lane(-6, -1, 0.0, 0.01)).state, S::AngularStop);
  ASSERT_EQ(d.until_change(lane(-6, -1, 0.0, 0.01)).state, S::Backward);
  if (at(S::Backward)) return;
  out = d.step(lane(-6, 1, 0.0, 0.05));
  EXPECT_LT(out.command.left, -0.05);
  EXPECT_LT(out.command.right, -0.05);
  for (int i = 0; i < 3; ++i) out = d.step(lane(2.5, 6));
  ASSERT_EQ(out.state, S::LinearStop) << out.reason;
  ASSERT_EQ(d.until_change(lane(2.5, 6)).state, S::RightTurnBegin);
  if (at(S::RightTurnBegin)) return;
  out = d.step(lane(2.5, 6, 0.0, -0.3));
  EXPECT_LT(out.command.left, 0.0);  // counter-clockwise spin
  EXPECT_GT(out.command.right, 0.0);
  ASSERT_EQ(d.step(lane(2.5, 6, 0.0, -0.71)).state, S::AngularStop);
  ASSERT_EQ(d.until_change(lane(2.5, 6, 0.0, -0.71)).state, S::RightTurnMid);
  out = d.step(lane(2.5, 6, 0.5, -0.71));
  EXPECT_GT(out.command.left, 0.0);  // forward toward +y
  out = d.step(lane(2.5, 6, 1.2, -0.71));
  ASSERT_EQ(out.state, S::LinearStop) << out.reason;
  EXPECT_NE(out.reason.find("centred in the target lane"), std::string::npos) << out.reason;
  ASSERT_EQ(d.until_change(lane(1, 6, 0.0, -0.71)).state, S::RightTurnMerge);
  out = d.step(lane(1, 6, 0.0, -0.5));
  EXPECT_GT(out.command.left, 0.0);  // clockwise back
  out = d.step(lane(1, 6, 0.0, -0.3));
  ASSERT_EQ(out.state, S::AngularStop);
  ASSERT_EQ(d.until_change(lane(1, 6, 0.0, -0.3)).state, S::EntryBack);
  ASSERT_EQ(d.step(lane(1, 6, 0.0, -0.01)).state, S::AngularStop);
  ASSERT_EQ(d.until_change(lane(1, 6, 0.0, -0.01)).state, S::Forward);
  EXPECT_EQ(d.fsm.lane(), 2u);
}

TEST(Fsm, FullLanePatternForwardTurnBackwardTurn) {
  Driver d;
  drive(d, S::End);  // never reached: runs the whole pattern
  EXPECT_EQ(d.fsm.state(), S::Forward);
}

TEST(Fsm, StaysInitialUntilTracking) {
  Driver d;
  nav::Selection s;
  s.status = nav::TrackStatus::Initialising;
  const auto out = d.step(s);
  EXPECT_EQ(out.state, S::Initial);
  EXPECT_EQ(out.command.left, 0.0);
  EXPECT_EQ(d.step(lane(0.5, 4)).state, S::Forward);
  Driver b;
  EXPECT_EQ(b.step(lane(-4, -0.5)).state, S::Backward);  // rows only behind
}

TEST(Fsm, EndOfRowNeedsConsecutiveHits) {
  Driver d;
  drive(d, S::Forward);
  // Beyond 1.45 m but not yet the 2.23 m needed before a lane change: no hit.
  for (int i = 0; i < 5; ++i) EXPECT_EQ(d.step(lane(-6, -1.6)).state, S::Forward);
  for (int round = 0; round < 3; ++round) {
    d.step(lane(-6, -2.5));
    d.step(lane(-6, -2.5));
    EXPECT_EQ(d.step(lane(-6, 1.0)).state, S::Forward);  // a miss resets the count
  }
  d.step(lane(-6, -2.5));
  d.step(lane(-6, -2.5));
  EXPECT_EQ(d.step(lane(-6, -2.5)).state, S::LinearStop);
}

TEST(Fsm, PredictedLinesDoNotBlockBackwardEndOfRow) {
  Driver d;
  drive(d, S::Backward);
  auto s = lane(2.5, 6);
  for (std::size_t i : {0u, 3u}) {
    s.lines[i].found = false;
    s.lines[i].line.predicted = true;
    s.lines[i].line.x_min = s.lines[i].line.x_max = 0.0;
  }
  s.found_count = 2;
  nav::FsmOutput out;
  for (int i = 0; i < 3; ++i) out = d.step(s);
  EXPECT_EQ(out.state, S::LinearStop) << out.reason;
}

TEST(Fsm, RightTurnLosingLinesNeverJumpsToLeftTurn) {
  Driver d;
  drive(d, S::RightTurnBegin);
  nav::Selection empty = lane(2.5, 6, 0.0, -0.1);
  for (auto& l : empty.lines) l.found = false;
  empty.found_count = 0;
  // No line in view, but the estimate is sure: the spin goes on the same way.
  auto out = d.step(empty);
  EXPECT_EQ(out.state, S::RightTurnBegin);
  EXPECT_LT(out.command.left, 0.0);
  // Too uncertain: hold still, still in the right turn.
  empty.estimate.centre_sigma = 0.2;
  out = d.step(empty);
  EXPECT_EQ(out.state, S::RightTurnBegin);
  EXPECT_EQ(out.command.left, 0.0);
  EXPECT_NE(out.reason.find("holding still"), std::string::npos);
  out = d.step(lane(2.5, 6, 0.0, -0.2));  // lines back: the right turn resumes
  EXPECT_EQ(out.state, S::RightTurnBegin);
  EXPECT_LT(out.command.left, 0.0);
}

TEST(Fsm, StopExitsWhenStillWithoutNoise) {
  Driver d;
  drive(d, S::Forward);
  nav::FsmOutput out;
  for (int i = 0; i < 3; ++i) out = d.step(lane(-6, -2.5));
  ASSERT_EQ(out.state, S::LinearStop);
  const double entered = d.t;
  // Identical readings are a stopped robot: leave after the dwell, not before.
  out = d.until_change(lane(-6, -2.5));
  EXPECT_EQ(out.state, S::LeftTurnBegin);
  EXPECT_GE(d.t - entered, d.fsm.params().stop_dwell);
  EXPECT_LT(d.t - entered, d.fsm.params().stop_timeout);
  EXPECT_NE(out.reason.find("stopped"), std::string::npos);
}

TEST(Fsm, StopWaitsWhileRowsStillMove) {
  Driver d;
  drive(d, S::Forward);
  for (int i = 0; i < 3; ++i) d.step(lane(-6, -2.5));
  ASSERT_EQ(d.fsm.state(), S::LinearStop);
  const double entered = d.t;
  const double timeout = d.fsm.params().stop_timeout;
  double end = -2.5;
  nav::FsmOutput out;
  while (d.fsm.state() == S::LinearStop && d.t - entered < 3 * timeout)
    out = d.step(lane(-6, end -= 0.05));
  // Moving rows never count as stopped: the timeout, and only the timeout, ends the stop, on the
  // first 0.25 s step that reaches it.
  ASSERT_NE(d.fsm.state(), S::LinearStop) << "still in LinearStop after " << d.t - entered << " s";
  EXPECT_EQ(out.state, S::LeftTurnBegin) << out.reason;
  EXPECT_GE(d.t - entered, timeout - 1e-9);
  EXPECT_LT(d.t - entered, timeout + 0.25 - 1e-9);
  EXPECT_NE(out.reason.find("taken as stopped after"), std::string::npos) << out.reason;
}

TEST(Fsm, StopUsesMeasuredWheelSpeeds) {
  Driver d;
  drive(d, S::Forward);
  for (int i = 0; i < 3; ++i) d.step(lane(-6, -2.5));
  for (int i = 0; i < 6; ++i)
    EXPECT_EQ(d.step(lane(-6, -2.5), nav::WheelSpeeds{0.1, 0.1}).state, S::LinearStop);
  d.step(lane(-6, -2.5), nav::WheelSpeeds{0.0, 0.0});
  d.step(lane(-6, -2.5), nav::WheelSpeeds{0.0, 0.001});
  EXPECT_EQ(d.step(lane(-6, -2.5), nav::WheelSpeeds{0.0, 0.0}).state, S::LeftTurnBegin);
}

nav::Selection unseen(double centre_sigma) {
  auto held = lane(-3, 3);
  for (auto& l : held.lines) l.found = false;
  held.found_count = 0;
  held.estimate.centre_sigma = centre_sigma;
  return held;
}

TEST(Fsm, RowsOutOfViewAreCrossedOnTheEstimateAndSlowTheRobot) {
  Driver d;
  drive(d, S::Forward);
  const auto full = d.step(lane(-3, 3));
  ASSERT_GT(full.command.left, 0.1);
  // No row found, but the estimate is sure enough: drive on.
  auto out = d.step(unseen(0.02));
  EXPECT_EQ(out.state, S::Forward);
  EXPECT_NEAR(out.command.left, full.command.left, 1e-9);
  // Less sure: slower, in proportion.
  out = d.step(unseen(0.06));
  const double f = 1.0 - (1.0 - d.fsm.params().min_speed_factor) * 0.5;
  EXPECT_NEAR(out.command.left, f * full.command.left, 1e-9);
  EXPECT_NEAR(out.command.right, f * full.command.right, 1e-9);
}

TEST(Fsm, TooUncertainHoldsStillAndResumesWhenRowsReturn) {
  Driver d;
  drive(d, S::Forward);
  for (int i = 0; i < 20; ++i) {
    const auto out = d.step(unseen(0.10));
    EXPECT_EQ(out.state, S::Forward);
    EXPECT_EQ(out.command.left, 0.0);
    EXPECT_EQ(out.command.right, 0.0);
    EXPECT_NE(out.reason.find("rows lost"), std::string::npos) << out.reason;
  }
  const auto out = d.step(lane(-3, 3));
  EXPECT_EQ(out.state, S::Forward);
  EXPECT_GT(out.command.left, 0.1) << out.reason;
}

TEST(Fsm, HeldTooLongEndsTheMission) {
  Driver d;
  drive(d, S::Forward);
  nav::FsmOutput out;
  const double t0 = d.t;
  do {
    out = d.step(unseen(0.10));
    EXPECT_EQ(out.command.left, 0.0);
    EXPECT_EQ(out.command.right, 0.0);
  } while (out.state == S::Forward && d.t - t0 < 2 * d.fsm.params().lost_timeout);
  EXPECT_EQ(out.state, S::Lost);
  EXPECT_TRUE(out.transitioned);
  EXPECT_NE(out.reason.find("rows lost"), std::string::npos);
  EXPECT_NEAR(d.t - t0, d.fsm.params().lost_timeout + 0.25, 0.26);
  out = d.step(lane(-3, 3));  // terminal: no driving on
  EXPECT_EQ(out.state, S::Lost);
  EXPECT_EQ(out.command.left, 0.0);
}

TEST(Fsm, PlantsAheadOnALaneRowHoldTheRobotInTheLane) {
  Driver d;
  drive(d, S::Forward);
  // The lines say every row ended behind, but the points show the right row going on ahead
  // (its next segment was not found as a line): no end of row.
  engrais::geometry::PointSet ahead;
  for (double x : {1.0, 1.4, 1.8, 2.2}) ahead.push_back({x, -0.6});
  nav::FsmOutput out;
  for (int i = 0; i < 6; ++i) out = d.step(lane(-6, -2.5), std::nullopt, std::nullopt, &ahead);
  EXPECT_EQ(out.state, S::Forward) << out.reason;
  // Plants off the rows (weeds in the lane) do not.
  engrais::geometry::PointSet weeds;
  for (double x : {1.0, 1.4, 1.8, 2.2}) weeds.push_back({x, 0.1});
  for (int i = 0; i < 3; ++i) out = d.step(lane(-6, -2.5), std::nullopt, std::nullopt, &weeds);
  EXPECT_EQ(out.state, S::LinearStop) << out.reason;
}

TEST(Fsm, LaneInputsOverrideTheSelectionsForLaneFollowing) {
  Driver d;
  drive(d, S::Forward);
  const auto out = d.step(lane(-3, 3), std::nullopt, nav::ControlInputs{0.6, 0.0});
  ASSERT_TRUE(out.inputs);
  EXPECT_DOUBLE_EQ(out.inputs->ratio, 0.6);
  EXPECT_LT(out.command.left, out.command.right);  // above the right row: turn left
}

TEST(Fsm, NanLineNeverReachesTheWheels) {
  Driver d;
  drive(d, S::Forward);
  auto s = lane(-3, 3);
  s.lines[1].line.intercept = NAN;
  s.lines[2].line.intercept = NAN;
  const auto out = d.step(s);
  EXPECT_TRUE(std::isfinite(out.command.left) && std::isfinite(out.command.right));
  EXPECT_EQ(out.command.left, 0.0);
}

TEST(Fsm, EndsAfterTheLastLane) {
  nav::FsmParams p;
  p.turn_times = 1;
  Driver d(p);
  d.step(lane(-3, 3));
  nav::FsmOutput out;
  for (int i = 0; i < 3; ++i) out = d.step(lane(-6, -1.5));  // 1.45 m is enough here
  ASSERT_EQ(out.state, S::LinearStop);
  out = d.until_change(lane(-6, -1.5));
  EXPECT_EQ(out.state, S::End);
  EXPECT_NE(out.reason.find("last lane"), std::string::npos);
  EXPECT_EQ(d.step(lane(-3, 3)).command.left, 0.0);
}

TEST(Fsm, RejectsInconsistentParams) {
  nav::FsmParams p;
  p.turn_merge_angle = 1.0;  // above the begin angle
  EXPECT_THROW(nav::StateMachine{p}, std::invalid_argument);
}

TEST(Fsm, AsksTheControllerOnlyWhileFollowingALaneInItsDirectionOfTravel) {
  Driver d;
  const auto tilted = lane(-3, 3, 0.0, 0.1);
  EXPECT_FALSE(d.fsm.controller_inputs(tilted));  // Initial: nothing to follow yet
  drive(d, S::Forward);
  const auto forward = d.fsm.controller_inputs(tilted);
  ASSERT_TRUE(forward);
  EXPECT_NEAR(forward->angle, 0.1, 1e-9);
  EXPECT_FALSE(d.fsm.controller_inputs(nav::Selection{}));  // nothing usable
  Driver b;
  drive(b, S::Backward);
  const auto backward = b.fsm.controller_inputs(tilted);
  ASSERT_TRUE(backward);
  EXPECT_NEAR(backward->angle, -0.1, 1e-9);  // the forward problem seen from behind
  EXPECT_DOUBLE_EQ(backward->ratio, forward->ratio);
}

TEST(Fsm, NoAnswerFromTheControllerHoldsTheRobotStill) {
  Driver d;
  drive(d, S::Forward);
  d.t += 0.25;
  auto out = d.fsm.step(d.t, lane(-3, 3, 0.05), kD, std::nullopt);
  EXPECT_EQ(out.state, S::Forward);
  EXPECT_EQ(out.command.left, 0.0);
  EXPECT_EQ(out.command.right, 0.0);
  EXPECT_NE(out.reason.find("gave no output"), std::string::npos) << out.reason;
  d.t += 0.25;
  out = d.fsm.step(d.t, lane(-3, 3, 0.05), kD, nav::WheelCommand{NAN, 0.1});
  EXPECT_EQ(out.command.left, 0.0);  // a NaN answer is no answer
}

}  // namespace

TEST(Fsm, LanePatternParsesTheFieldRobotEventNotation) {
  EXPECT_EQ(nav::parse_lane_pattern("S-3L-2L-2R-1R-5L-F"), (std::vector<int>{3, 2, -2, -1, 5}));
  EXPECT_EQ(nav::parse_lane_pattern("S-F"), std::vector<int>{});
  for (const char* bad : {"3L-F", "S-3L", "S-0L-F", "S-L-F", "S-2X-F", "S-2L--F", "S-1e2L-F"}) {
    try {
      nav::parse_lane_pattern(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

TEST(Fsm, LanePatternTurnsTowardTheNamedSideOfTravel) {
  // "S-2R-1R-F": forward, then two lanes to the right of the direction of travel (-y), spinning
  // counter-clockwise; the MID phase ends two lanes over, as the selection's lane index says.
  nav::FsmParams p;
  p.pattern = {-2, -1};
  Driver d(p);
  EXPECT_EQ(d.fsm.lanes_to_drive(), 3u);
  ASSERT_EQ(d.step(lane(-3, 3)).state, S::Forward);
  // 2 lanes need 0.8 + 2 * 1.2 / tan(40 deg) = 3.66 m past the row ends.
  for (int i = 0; i < 5; ++i) EXPECT_EQ(d.step(lane(-6, -2.5)).state, S::Forward);
  nav::FsmOutput out;
  for (int i = 0; i < 3; ++i) out = d.step(lane(-8, -3.8));
  ASSERT_EQ(out.state, S::LinearStop) << out.reason;
  ASSERT_EQ(d.until_change(lane(-8, -3.8)).state, S::RightTurnBegin);
  out = d.step(lane(-8, -3.8, 0.0, -0.3));
  EXPECT_LT(out.command.left, 0.0);  // counter-clockwise
  ASSERT_EQ(d.step(lane(-8, -3.8, 0.0, -0.71)).state, S::AngularStop);
  ASSERT_EQ(d.until_change(lane(-8, -3.8, 0.0, -0.71)).state, S::RightTurnMid);
  // One lane over (re-indexed: lane index -1, 0.1 m short of that lane's centre): go on.
  auto one_over = lane(-8, -3.8, 0.1, -0.71);
  one_over.lane_index = -1;
  out = d.step(one_over);
  EXPECT_EQ(out.state, S::RightTurnMid);
  EXPECT_LT(out.command.left, 0.0);  // reversing toward -y after a forward lane
  auto two_over = lane(-8, -3.8, 0.01, -0.71);
  two_over.lane_index = -2;
  out = d.step(two_over);
  ASSERT_EQ(out.state, S::LinearStop) << out.reason;
}

namespace {

// A row's last plant `ahead` m along the robot's own axis, in the strip its wheels cover, and
// the plant before it along the rows (at `row_angle` in the robot frame), farther out.
engrais::geometry::PointSet plant_in_path(double ahead, double row_angle = 0.0) {
  const double away = ahead >= 0.0 ? 1.0 : -1.0;
  return {{ahead, 0.1},
          {ahead + away * 0.5 * std::cos(row_angle), 0.1 + away * 0.5 * std::sin(row_angle)}};
}

}  // namespace

TEST(Fsm, MidHoldsItsHeadingToTheRows) {
  Driver d;
  drive(d, S::LeftTurnMid);
  ASSERT_EQ(d.fsm.state(), S::LeftTurnMid);
  // Turned less than planned (the rows read 0.6 rad, 0.698 planned): the rows' angle rises as
  // the robot turns clockwise, so the left wheel runs faster than the right.
  auto out = d.step(lane(-6, -2.5, 0.4, 0.6));
  EXPECT_GT(out.command.left, out.command.right + 0.01) << "turn clockwise while reversing";
  // Turned more: the other way; on the planned heading: straight.
  out = d.step(lane(-6, -2.5, 0.4, 0.8));
  EXPECT_LT(out.command.left, out.command.right - 0.01);
  out = d.step(lane(-6, -2.5, 0.4, d.fsm.params().turn_begin_angle));
  EXPECT_NEAR(out.command.left, out.command.right, 1e-12);
}

TEST(Fsm, MidStopsForAPlantInItsPathAndOnOverrun) {
  Driver d;
  drive(d, S::LeftTurnMid);
  ASSERT_EQ(d.fsm.state(), S::LeftTurnMid);
  // Reversing: a plant behind the robot, in its wheels' strip, holds it.
  const auto behind = plant_in_path(-0.4, 0.71);
  auto out = d.step(lane(-6, -2.5, 0.4, 0.71), std::nullopt, std::nullopt, &behind);
  EXPECT_EQ(out.command.left, 0.0);
  EXPECT_EQ(out.command.right, 0.0);
  EXPECT_NE(out.reason.find("in the turn's path"), std::string::npos) << out.reason;
  // Ahead of it they are not in the way, and neither is a lone weed behind it.
  const auto ahead = plant_in_path(0.4, 0.71);
  out = d.step(lane(-6, -2.5, 0.4, 0.71), std::nullopt, std::nullopt, &ahead);
  EXPECT_LT(out.command.left, 0.0) << out.reason;
  const engrais::geometry::PointSet weed{{-0.4, 0.1}};
  out = d.step(lane(-6, -2.5, 0.4, 0.71), std::nullopt, std::nullopt, &weed);
  EXPECT_LT(out.command.left, 0.0) << out.reason;
  // Never reaching the target lane: after twice the planned diagonal the turn stops.
  const double planned = kD / std::sin(d.fsm.params().turn_begin_angle);
  const double speed = d.fsm.params().mid_speed * d.fsm.params().unit_speed;
  for (int i = 0; i < static_cast<int>((2 * planned + 1.1) / speed / 0.25) + 4; ++i)
    out = d.step(lane(-6, -2.5, 0.4, 0.71));
  EXPECT_EQ(out.command.left, 0.0);
  EXPECT_NE(out.reason.find("without reaching the target lane"), std::string::npos) << out.reason;
}

TEST(Fsm, CreepsOnAnUncertainEstimateOnlyWhileNoPlantIsInTheWay) {
  Driver d;
  drive(d, S::Forward);
  const engrais::geometry::PointSet clear{{2.0, 0.6}, {2.0, -0.6}};
  // Too uncertain to steer between rows, but nothing in the way: on, slowly.
  auto out = d.step(unseen(0.12), std::nullopt, std::nullopt, &clear);
  EXPECT_EQ(out.state, S::Forward);
  EXPECT_GT(out.command.left, 0.0) << out.reason;
  EXPECT_NE(out.reason.find("creeping"), std::string::npos) << out.reason;
  // Rows of plants every 0.5 m, from 2 m behind to 3 m ahead, at these offsets.
  const auto rows_at = [](std::initializer_list<double> offsets) {
    engrais::geometry::PointSet plants;
    for (double y : offsets)
      for (double x = -2.0; x <= 3.0; x += 0.5) plants.push_back({x, y, 1.0});
    return plants;
  };
  // A row's plant ahead in the wheels' strip (the robot has drifted 0.25 m toward it): held.
  const auto blocked = rows_at({0.35, -0.85});
  out = d.step(unseen(0.12), std::nullopt, std::nullopt, &blocked);
  EXPECT_EQ(out.command.left, 0.0);
  EXPECT_NE(out.reason.find("in the wheels' path"), std::string::npos) << out.reason;
  // Two weeds lined up in the strip between rows in view are not a row: on.
  auto weeds = rows_at({0.6, -0.6});
  weeds.push_back({0.5, 0.1, 1.0});
  weeds.push_back({1.0, 0.1, 1.0});
  out = d.step(unseen(0.12), std::nullopt, std::nullopt, &weeds);
  EXPECT_GT(out.command.left, 0.0) << out.reason;
  // Beyond blind_sigma, or without points to check the way: held as before.
  out = d.step(unseen(0.25), std::nullopt, std::nullopt, &clear);
  EXPECT_EQ(out.command.left, 0.0);
  out = d.step(unseen(0.12));
  EXPECT_EQ(out.command.left, 0.0);
}

TEST(Fsm, ApproachCreepsTowardRowsInViewThenWaitsForTheLane) {
  nav::FsmParams p;
  Driver d(p);
  nav::Selection initialising;  // no lane yet
  initialising.lines.resize(4);
  const engrais::geometry::PointSet far_plants{{3.0, 0.7}, {3.5, -0.7}};
  auto out = d.step(initialising, std::nullopt, std::nullopt, &far_plants);
  EXPECT_EQ(out.state, S::Initial);
  EXPECT_DOUBLE_EQ(out.command.left, p.approach_speed) << out.reason;
  EXPECT_DOUBLE_EQ(out.command.right, p.approach_speed);
  // The selector found a pair this period: hold while it confirms.
  initialising.init_samples = 1;
  out = d.step(initialising, std::nullopt, std::nullopt, &far_plants);
  EXPECT_EQ(out.command.left, 0.0);
  // Nothing in view ahead, corrupt data, or a plant in the way: no creeping.
  const engrais::geometry::PointSet behind_only{{-2.0, 0.7}};
  out = d.step(initialising, std::nullopt, std::nullopt, &behind_only);
  EXPECT_EQ(out.command.left, 0.0);
  EXPECT_NE(out.reason.find("no plant in view ahead"), std::string::npos) << out.reason;
  initialising.rejected_inputs = 2;
  out = d.step(initialising, std::nullopt, std::nullopt, &far_plants);
  EXPECT_EQ(out.command.left, 0.0);
  initialising.rejected_inputs = 0;
  const engrais::geometry::PointSet in_the_way{{0.5, 0.1}, {3.0, 0.7}};
  out = d.step(initialising, std::nullopt, std::nullopt, &in_the_way);
  EXPECT_EQ(out.command.left, 0.0);
  // Rows in view turned from the robot's heading: it turns along them before creeping
  // (counter-clockwise for rows pointing left), whatever lines the selector saw.
  const auto rows_at = [](double angle) {
    engrais::geometry::PointSet plants;
    for (double across : {-0.5, 0.5})
      for (double along = 2.0; along <= 4.0; along += 0.4)
        plants.push_back({std::cos(angle) * along - std::sin(angle) * across,
                          std::sin(angle) * along + std::cos(angle) * across, 1.0});
    return plants;
  };
  const auto turned = rows_at(0.3);
  initialising.init_heading = -0.3;  // a weed line: not what the robot turns by
  out = d.step(initialising, std::nullopt, std::nullopt, &turned);
  EXPECT_LT(out.command.left, 0.0) << out.reason;
  EXPECT_GT(out.command.right, 0.0);
  EXPECT_NE(out.reason.find("turning along the rows in view (17."), std::string::npos)
      << out.reason;
  // Nearly along them it creeps, steering onto their heading (0.02 rad to the left) rather than
  // straight on, which the wheels' slip would turn away.
  const auto aligned = rows_at(0.02);
  const auto creeps_along = [&](const nav::FsmOutput& o) {
    EXPECT_DOUBLE_EQ(0.5 * (o.command.left + o.command.right), p.approach_speed) << o.reason;
    EXPECT_GT(o.command.right, o.command.left) << o.reason;
  };
  out = d.step(initialising, std::nullopt, std::nullopt, &aligned);
  creeps_along(out);
  // With the rows' direction in view, a lone weed in the wheels' path does not hold the robot
  // (it would for good: weeds do not move), a row running under a wheel does.
  auto weed_ahead = aligned;
  weed_ahead.push_back({0.5, 0.1, 1.0});
  out = d.step(initialising, std::nullopt, std::nullopt, &weed_ahead);
  creeps_along(out);
  auto row_under_a_wheel = aligned;
  for (double along = 0.5; along <= 2.5; along += 0.4)
    row_under_a_wheel.push_back({along, 0.3, 1.0});
  out = d.step(initialising, std::nullopt, std::nullopt, &row_under_a_wheel);
  EXPECT_EQ(out.command.left, 0.0);
  EXPECT_NE(out.reason.find("in the wheels' path"), std::string::npos) << out.reason;
  // At most approach_distance in all (measured wheel speeds count the distance).
  const nav::WheelSpeeds creeping{p.approach_speed, p.approach_speed};
  int moving = 2;  // the two periods above that crept (rows aligned, a lone weed ahead)
  for (int i = 0; i < 400; ++i) {
    out = d.step(initialising, creeping, std::nullopt, &far_plants);
    if (out.command.left > 0.0) ++moving;
  }
  EXPECT_NEAR(moving * 0.25 * p.approach_speed, p.approach_distance, 0.05);
  EXPECT_NE(out.reason.find("without finding a lane"), std::string::npos) << out.reason;
}

TEST(Fsm, ApproachKeepsTheRowsDirectionOnceSeenWhenTheyNoLongerShowIt) {
  nav::FsmParams p;
  Driver d(p);
  nav::Selection initialising;
  initialising.lines.resize(4);
  // Two rows 1 m apart, 2-4 m ahead, running 0.3 rad to the robot's left.
  engrais::geometry::PointSet turned;
  for (double across : {-0.5, 0.5})
    for (double along = 2.0; along <= 4.0; along += 0.4)
      turned.push_back({std::cos(0.3) * along - std::sin(0.3) * across,
                        std::sin(0.3) * along + std::cos(0.3) * across, 1.0});
  const nav::WheelSpeeds still{0.0, 0.0};
  auto out = d.step(initialising, still, std::nullopt, &turned);
  EXPECT_LT(out.command.left, 0.0) << out.reason;
  // Then, for longer than the plants are remembered, too few plants in view to show a
  // direction (sparse rows): the robot still turns along the rows it saw, rather than creep on
  // across them.
  const engrais::geometry::PointSet sparse{{3.0, 0.7}, {3.5, -0.7}};
  for (int i = 0; i < 12; ++i) out = d.step(initialising, still, std::nullopt, &sparse);
  EXPECT_LT(out.command.left, 0.0) << out.reason;
  EXPECT_GT(out.command.right, 0.0);
  EXPECT_NE(out.reason.find("turning along the rows in view (17."), std::string::npos)
      << out.reason;
  // As the wheels turn it counter-clockwise the rows' direction turns with it, and once along
  // them it creeps on.
  const double v = p.spin_speed * p.unit_speed;
  const nav::WheelSpeeds spinning{-v, v};
  int spins = 0;
  for (; spins < 20; ++spins) {
    out = d.step(initialising, spinning, std::nullopt, &sparse);
    if (!(out.command.left < 0.0)) break;
  }
  const double per_step = 2.0 * v / p.wheel_separation * 0.25;
  EXPECT_NEAR(spins * per_step, 0.3 - p.entry_heading, per_step + 1e-9);
  EXPECT_DOUBLE_EQ(0.5 * (out.command.left + out.command.right), p.approach_speed) << out.reason;
}

TEST(Fsm, ALaneEndsOnlyOnceTheTurnsDiagonalIsClearOfRowPlants) {
  Driver d;
  drive(d, S::Forward);
  // The rows end behind the robot, but a row of plants lies where the coming left turn's
  // diagonal will reverse (back and to the left of the robot, 1.2 m rows).
  const engrais::geometry::PointSet in_the_way{{-1.2, 1.0}, {-1.7, 1.0}, {-2.2, 1.0}};
  nav::FsmOutput out;
  for (int i = 0; i < 6; ++i) out = d.step(lane(-6, -2.5), std::nullopt, std::nullopt, &in_the_way);
  EXPECT_EQ(out.state, S::Forward) << out.reason;
  EXPECT_GT(out.command.left, 0.0);
  // A lone weed there does not hold it, and once the way is clear the lane ends.
  const engrais::geometry::PointSet weed{{-1.2, 1.0}};
  for (int i = 0; i < 3; ++i) out = d.step(lane(-6, -2.5), std::nullopt, std::nullopt, &weed);
  EXPECT_EQ(out.state, S::LinearStop) << out.reason;
}
