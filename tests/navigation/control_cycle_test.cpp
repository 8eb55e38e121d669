// The FSM's control period split at the controller: the order of begin() and finish() is enforced,
// and the lane guidance only runs while the FSM follows a lane.
#include "engrais/navigation/control_cycle.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "engrais/navigation/fuzzy_controller.hpp"
#include "test_helpers.hpp"

namespace nav = engrais::navigation;

namespace {

constexpr double kD = 1.2;

nav::Selection lane(double lateral = 0.0) {
  return navtest::selection(navtest::rows(kD, lateral), kD);
}

TEST(ControlCycle, BeginAndFinishAlternate) {
  nav::ControlCycle cycle;
  EXPECT_THROW(cycle.finish(std::nullopt), std::logic_error);
  EXPECT_FALSE(cycle.begin(0.25, lane(), {}));  // Initial: the controller is not asked
  EXPECT_TRUE(cycle.pending());
  EXPECT_DOUBLE_EQ(cycle.pending_time(), 0.25);
  EXPECT_THROW(cycle.begin(0.5, lane(), {}), std::logic_error);
  const auto out = cycle.finish(std::nullopt);
  EXPECT_EQ(out.state, nav::FsmState::Forward);
  EXPECT_FALSE(cycle.pending());
}

TEST(ControlCycle, FollowsTheLaneWithTheControllersAnswer) {
  nav::ControlCycle cycle;
  const auto fuzzy = nav::FuzzyController::from_file(navtest::kFll);
  cycle.begin(0.25, lane(), {});
  cycle.finish(std::nullopt);
  // 0.1 m left of the lane centre: the guidance's filtered ratio says so, and the answer drives.
  const auto ask = cycle.begin(0.5, lane(0.1), {});
  ASSERT_TRUE(ask);
  EXPECT_LT(ask->ratio, 0.0);  // nearer the left row
  const auto out = cycle.finish(fuzzy.command(ask->ratio, ask->angle));
  EXPECT_EQ(out.state, nav::FsmState::Forward);
  EXPECT_GT(out.command.left, 0.1);
  EXPECT_GT(out.command.left, out.command.right);  // left of centre: turn right
}

}  // namespace
