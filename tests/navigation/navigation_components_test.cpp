// The navigation components on a bus with the virtual executor: engrais::RowSelector,
// engrais::FuzzyController and engrais::RowFsm each alone (messages in -> messages out, bad
// parameters), and the three wired by topics against the Navigator facade, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "engrais/components/navigation_conversions.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/navigation/fuzzy_controller.hpp"
#include "engrais/navigation/navigator.hpp"
#include "error_of.hpp"
#include "support/component_rig.hpp"
#include "test_helpers.hpp"

namespace engrais {
namespace {

namespace nav = navigation;
using engrais_msgs::msg::ControlInputs;
using engrais_msgs::msg::LineSet;
using engrais_msgs::msg::NavState;
using engrais_msgs::msg::RowSelection;
using engrais_msgs::msg::WheelCommand;
using std::chrono::milliseconds;

const std::string kFllParam = "fll: '" + navtest::kFll + "'";

const std::map<std::string, std::string> kSelectorRemaps{{"front_lines", "/front/lines"},
                                                         {"back_lines", "/back/lines"},
                                                         {"selection", "/nav/selection"},
                                                         {"wheel_command", "/wheels/command"}};
const std::map<std::string, std::string> kFuzzyRemaps{{"inputs", "/nav/control_inputs"},
                                                      {"command", "/nav/lane_command"}};
const std::map<std::string, std::string> kFsmRemaps{{"selection", "/nav/selection"},
                                                    {"control_inputs", "/nav/control_inputs"},
                                                    {"lane_command", "/nav/lane_command"},
                                                    {"wheel_command", "/wheels/command"},
                                                    {"state", "/nav/state"}};

// Everything the navigation components publish.
struct Received {
  std::vector<RowSelection> selections;
  std::vector<ControlInputs> inputs;
  std::vector<WheelCommand> lane_commands, wheels;
  std::vector<NavState> states;
  void attach(composition::Context& c) {
    c.subscribe<RowSelection>("/nav/selection",
                              [this](const auto& m) { selections.push_back(*m); });
    c.subscribe<ControlInputs>("/nav/control_inputs",
                               [this](const auto& m) { inputs.push_back(*m); });
    c.subscribe<WheelCommand>("/nav/lane_command",
                              [this](const auto& m) { lane_commands.push_back(*m); });
    c.subscribe<WheelCommand>("/wheels/command", [this](const auto& m) { wheels.push_back(*m); });
    c.subscribe<NavState>("/nav/state", [this](const auto& m) { states.push_back(*m); });
  }
};

double seconds(const std_msgs::msg::Header& h) {
  return composition::to_seconds(composition::from_stamp(h.stamp()));
}

LineSet line_set(composition::Time stamp, const geometry::LineList& lines) {
  LineSet m;
  m.header(components::make_header(stamp, "sick_front_link"));
  for (const auto& l : lines) m.lines().push_back(components::to_message(l));
  return m;
}

// Rows at y = +-0.6 and +-1.8 in the front lidar's frame, `lateral` m to the right.
geometry::LineList front_rows(double lateral = 0.0, double x_min = 0.2, double x_max = 3.0) {
  geometry::LineList l;
  for (double b : {1.8, 0.6, -0.6, -1.8})
    l.push_back(navtest::line(0.0, b - lateral, x_min, x_max, 20));
  return l;
}

// A tracking selection of four rows of a 1.2 m lane, as the selector would publish it.
RowSelection tracking_selection(composition::Time stamp, double lateral = 0.0,
                                std::int32_t lane_shifts = 0, double x_min = -3.0,
                                double x_max = 3.0) {
  RowSelection m = components::to_message(
      navtest::selection(navtest::rows(1.2, lateral, 0.0, x_min, x_max), 1.2), {});
  m.header(components::make_header(stamp, "base_link"));
  m.lane_shifts(lane_shifts);
  return m;
}

// Builds a component from `yaml` and expects a GraphError naming every one of `needles`.
void expect_parameter_error(const std::string& type, const std::string& yaml,
                            const std::map<std::string, std::string>& remaps,
                            std::initializer_list<std::string_view> needles) {
  testing::ComponentRig rig;
  const std::string what =
      composition::test_support::error_of([&] { rig.make(type, "component", yaml, remaps); });
  for (const auto needle : needles) EXPECT_NE(what.find(needle), std::string::npos) << what;
}

// --- engrais::RowSelector ------------------------------------------------------------------------

// A row selector fed by a stand-in for the front findlines.
struct SelectorRig {
  testing::ComponentRig rig;
  Received got;
  std::unique_ptr<composition::Component> selector;
  composition::Publisher<LineSet> front;
  explicit SelectorRig(const std::string& params = "{}") {
    got.attach(rig.context("probe"));
    selector = rig.make("engrais::RowSelector", "selector", params, kSelectorRemaps);
    front = rig.context("findlines").publisher<LineSet>("/front/lines");
  }
  // `periods` periods, each with one line set at its start: enough to initialise (10).
  void see(const geometry::LineList& rows, int periods = 12) {
    for (int i = 0; i < periods; ++i) {
      front.publish(line_set(rig.now(), rows));
      rig.run_for(milliseconds(250));
    }
  }
};

TEST(RowSelectorComponent, PublishesTheFusedSelectionEveryPeriod) {
  SelectorRig s("{period: 0.25}");
  s.see(front_rows());
  ASSERT_EQ(s.got.selections.size(), 12u);
  const RowSelection& last = s.got.selections.back();
  EXPECT_DOUBLE_EQ(seconds(last.header()), 3.0);
  EXPECT_EQ(last.header().frame_id(), "base_link");
  EXPECT_EQ(last.status(), components::track_status::TRACKING);
  EXPECT_NEAR(last.row_spacing(), 1.2, 1e-9);
  ASSERT_EQ(last.lines().size(), 4u);
  // Robot frame: the front lidar sits 0.5 m ahead of the robot centre.
  EXPECT_NEAR(last.lines()[0].line().x_min(), 0.7, 1e-9);
  EXPECT_NEAR(last.lines()[1].line().intercept(), 0.6, 1e-9);
  EXPECT_TRUE(last.lines()[1].found());
  EXPECT_EQ(last.found_count(), 4u);
  EXPECT_LE(last.lidar_silence(), 0.25);  // lines came at the start of the period
  EXPECT_EQ(last.lane_shifts(), 0);
  EXPECT_EQ(s.got.selections.front().status(), components::track_status::INITIALISING);
}

TEST(RowSelectorComponent, ReindexesTheLanesAsTheRobotCrossesIntoTheNext) {
  SelectorRig s;
  s.see(front_rows());
  ASSERT_EQ(s.got.selections.back().lane_shifts(), 0);
  // The robot slides left 5 cm a period (no odometry here): past 0.6 of a spacing from its
  // lane's centre it stands in the next lane toward +y.
  double lateral = 0.0;
  while (lateral < 0.9) s.see(front_rows(lateral += 0.05), 1);
  const RowSelection& now = s.got.selections.back();
  EXPECT_EQ(now.lane_shifts(), 1);
  ASSERT_TRUE(now.estimate().valid());
  EXPECT_NEAR(now.estimate().centre(), 1.2 - 0.9, 0.05);
  // The row that was slot 1 (the left lane row, +0.6 m at the start) is now slot 2.
  EXPECT_NEAR(now.lines()[2].line().intercept(), 0.6 - 0.9, 0.02);
  EXPECT_TRUE(now.lines()[2].found());
}

TEST(RowSelectorComponent, RejectsNonFiniteLinesAndReportsSilence) {
  SelectorRig s;
  auto rows = front_rows();
  rows[1].slope = NAN;
  s.see(rows, 1);
  s.rig.run_for(milliseconds(750));
  EXPECT_TRUE(s.rig.log->contains("non-finite"));
  ASSERT_EQ(s.got.selections.size(), 4u);
  EXPECT_DOUBLE_EQ(s.got.selections.back().lidar_silence(), 1.0);
}

TEST(RowSelectorComponent, BadParametersNameTheirKeyAndLine) {
  const auto& r = kSelectorRemaps;
  expect_parameter_error("engrais::RowSelector", "{selector: {num_lines: 3}}", r,
                         {"test.yaml:1:", "'num_lines': must be even"});
  expect_parameter_error("engrais::RowSelector", "{period: 0}", r, {"'period': must be positive"});
  expect_parameter_error("engrais::RowSelector", "{perod: 0.25}", r, {"perod"});
}

// --- engrais::FuzzyController --------------------------------------------------------------------

TEST(FuzzyControllerComponent, AnswersEachRequestWithItsStamp) {
  testing::ComponentRig rig;
  Received got;
  got.attach(rig.context("probe"));
  auto fuzzy = rig.make("engrais::FuzzyController", "fuzzy", "{" + kFllParam + ", max_speed: 0.22}",
                        kFuzzyRemaps);
  auto ask = rig.context("fsm").publisher<ControlInputs>("/nav/control_inputs");
  ControlInputs in;
  in.header(components::make_header(composition::from_seconds(1.25), "base_link"));
  in.ratio(-0.3);
  in.angle(0.05);
  ask.publish(in);
  rig.executor.drain();
  ASSERT_EQ(got.lane_commands.size(), 1u);
  const auto& answer = got.lane_commands[0];
  EXPECT_DOUBLE_EQ(seconds(answer.header()), 1.25);
  const auto expected = nav::FuzzyController::from_file(navtest::kFll).command(-0.3, 0.05);
  ASSERT_TRUE(expected);
  EXPECT_EQ(answer.left(), expected->left);
  EXPECT_EQ(answer.right(), expected->right);
  // No output (a NaN input) is still an answer, with NaN speeds, so the FSM does not wait.
  in.ratio(NAN);
  ask.publish(in);
  rig.executor.drain();
  ASSERT_EQ(got.lane_commands.size(), 2u);
  EXPECT_TRUE(std::isnan(got.lane_commands[1].left()));
}

TEST(FuzzyControllerComponent, BadParametersNameTheirKey) {
  expect_parameter_error("engrais::FuzzyController", "{fll: /nowhere.fll}", kFuzzyRemaps,
                         {"'fll'", "/nowhere.fll"});
  expect_parameter_error("engrais::FuzzyController", "{" + kFllParam + ", max_speed: -1}",
                         kFuzzyRemaps, {"'max_speed': must be positive"});
}

// --- engrais::RowFsm -----------------------------------------------------------------------------

struct FsmRig {
  testing::ComponentRig rig;
  Received got;
  std::unique_ptr<composition::Component> fsm;
  composition::Publisher<RowSelection> selection;
  composition::Publisher<WheelCommand> answer;
  explicit FsmRig(const std::string& params = "{}",
                  std::map<std::string, std::string> remaps = kFsmRemaps) {
    got.attach(rig.context("probe"));
    fsm = rig.make("engrais::RowFsm", "fsm", params, std::move(remaps));
    selection = rig.context("selector").publisher<RowSelection>("/nav/selection");
    answer = rig.context("fuzzy").publisher<WheelCommand>("/nav/lane_command");
  }
  void select(const RowSelection& s) {
    selection.publish(s);
    rig.executor.drain();
  }
  // One period; a request from the FSM is answered with a straight drive.
  void period(const RowSelection& s) {
    const std::size_t asked = got.inputs.size();
    select(s);
    if (got.inputs.size() > asked) reply(got.inputs.back(), 0.2, 0.2);
  }
  void reply(const ControlInputs& to, double left, double right) {
    WheelCommand c;
    c.header(to.header());
    c.left(left);
    c.right(right);
    answer.publish(c);
    rig.executor.drain();
  }
};

TEST(RowFsmComponent, AsksTheControllerWhileFollowingAndDrivesOnItsAnswer) {
  FsmRig f;
  // Initial -> Forward needs no controller: the command comes at once.
  f.select(tracking_selection(composition::from_seconds(0.25)));
  ASSERT_EQ(f.got.wheels.size(), 1u);
  EXPECT_EQ(f.got.states.back().state(), components::nav_state::FORWARD);
  EXPECT_TRUE(f.got.inputs.empty());
  // Following the lane: a request with the selection's stamp, and no command until the answer.
  f.select(tracking_selection(composition::from_seconds(0.5), 0.1));
  ASSERT_EQ(f.got.inputs.size(), 1u);
  EXPECT_DOUBLE_EQ(seconds(f.got.inputs[0].header()), 0.5);
  EXPECT_LT(f.got.inputs[0].ratio(), 0.0);  // nearer the left row
  EXPECT_EQ(f.got.wheels.size(), 1u);
  // An answer to another period is dropped.
  ControlInputs stale = f.got.inputs[0];
  stale.header().stamp(composition::to_stamp(composition::from_seconds(0.25)));
  f.reply(stale, 0.3, 0.3);
  EXPECT_EQ(f.got.wheels.size(), 1u);
  f.reply(f.got.inputs[0], 0.21, 0.17);
  ASSERT_EQ(f.got.wheels.size(), 2u);
  EXPECT_DOUBLE_EQ(f.got.wheels.back().left(), 0.21);
  EXPECT_DOUBLE_EQ(f.got.wheels.back().right(), 0.17);
  EXPECT_EQ(f.got.states.back().state(), components::nav_state::FORWARD);
  EXPECT_EQ(f.got.states.back().selected().size(), 4u);
}

TEST(RowFsmComponent, NoAnswerByTheNextPeriodHoldsTheRobotStill) {
  FsmRig f;
  f.select(tracking_selection(composition::from_seconds(0.25)));
  f.select(tracking_selection(composition::from_seconds(0.5)));
  ASSERT_EQ(f.got.inputs.size(), 1u);
  f.select(tracking_selection(composition::from_seconds(0.75)));  // the answer never came
  ASSERT_EQ(f.got.wheels.size(), 2u);
  EXPECT_EQ(f.got.wheels.back().left(), 0.0);
  EXPECT_EQ(f.got.wheels.back().right(), 0.0);
  EXPECT_NE(f.got.states.back().reason().find("gave no output"), std::string::npos);
  EXPECT_TRUE(f.rig.log->contains("no answer from the lane controller"));
  EXPECT_EQ(f.got.inputs.size(), 2u);  // and the new period asks again
  // A NaN answer (the controller had no output) stops too.
  f.reply(f.got.inputs.back(), NAN, NAN);
  EXPECT_EQ(f.got.wheels.back().left(), 0.0);
}

TEST(RowFsmComponent, LidarSilenceStopsTheWheels) {
  FsmRig f;
  f.select(tracking_selection(composition::from_seconds(0.25)));
  auto silent = tracking_selection(composition::from_seconds(0.5));
  silent.lidar_silence(0.75);
  f.select(silent);
  EXPECT_TRUE(f.got.inputs.empty());  // the FSM is not stepped on rows it cannot see
  EXPECT_EQ(f.got.wheels.back().left(), 0.0);
  EXPECT_NE(f.got.states.back().reason().find("lidar silence"), std::string::npos);
  EXPECT_TRUE(f.rig.log->contains("lidar silence"));
}

// A link outage as central sees it: the selections go on, with the line sets silent. The FSM is
// not stepped meanwhile, so it resumes in the state it had; a silence past
// operator_resume_after waits for an automatic-mode command on the resume port.
TEST(RowFsmComponent, LidarSilenceFreezesTheFsmAndALongOneWaitsForTheOperator) {
  std::map<std::string, std::string> remaps = kFsmRemaps;
  remaps["resume"] = "/teleop/mode";
  FsmRig f("{operator_resume_after: 2.0}", remaps);
  auto mode = f.rig.context("operator").publisher<engrais_msgs::msg::DriveMode>("/teleop/mode");
  double t = 0.25;
  f.period(tracking_selection(composition::from_seconds(t)));
  ASSERT_EQ(f.got.states.back().state(), components::nav_state::FORWARD);
  // Up to 1.5 s of silence: stopped, not stepped (no request to the controller), then driving.
  const std::size_t asked = f.got.inputs.size();
  for (double silence = 0.75; silence <= 1.5; silence += 0.25) {
    auto s = tracking_selection(composition::from_seconds(t += 0.25));
    s.lidar_silence(silence);
    f.period(s);
    EXPECT_EQ(f.got.wheels.back().left(), 0.0);
    EXPECT_EQ(f.got.states.back().state(), components::nav_state::FORWARD);
    EXPECT_NE(f.got.states.back().reason().find("resuming when line sets return"),
              std::string::npos)
        << f.got.states.back().reason();
  }
  EXPECT_EQ(f.got.inputs.size(), asked);
  f.period(tracking_selection(composition::from_seconds(t += 0.25)));
  EXPECT_DOUBLE_EQ(f.got.wheels.back().left(), 0.2);
  EXPECT_TRUE(f.rig.log->contains("line sets again"));
  // Three seconds of silence: still stopped once the lines are back, and said so.
  for (double silence = 0.75; silence <= 3.0; silence += 0.25) {
    auto s = tracking_selection(composition::from_seconds(t += 0.25));
    s.lidar_silence(silence);
    f.period(s);
  }
  EXPECT_NE(f.got.states.back().reason().find("waiting for the operator"), std::string::npos);
  for (int i = 0; i < 4; ++i) {
    f.period(tracking_selection(composition::from_seconds(t += 0.25)));
    EXPECT_EQ(f.got.wheels.back().left(), 0.0);
    EXPECT_EQ(f.got.states.back().state(), components::nav_state::FORWARD);
    EXPECT_NE(f.got.states.back().reason().find("waiting for the operator to resume"),
              std::string::npos)
        << f.got.states.back().reason();
  }
  // Manual mode does not resume; automatic does, and the FSM goes on in its lane.
  engrais_msgs::msg::DriveMode m;
  m.mode(engrais_msgs::msg::DriveMode_Constants::MANUAL);
  mode.publish(m);
  f.rig.executor.drain();
  f.period(tracking_selection(composition::from_seconds(t += 0.25)));
  EXPECT_EQ(f.got.wheels.back().left(), 0.0);
  m.mode(engrais_msgs::msg::DriveMode_Constants::AUTOMATIC);
  mode.publish(m);
  f.rig.executor.drain();
  f.period(tracking_selection(composition::from_seconds(t += 0.25)));
  EXPECT_DOUBLE_EQ(f.got.wheels.back().left(), 0.2);
  EXPECT_EQ(f.got.states.back().state(), components::nav_state::FORWARD);
  EXPECT_TRUE(f.rig.log->contains("resumed by the operator"));
}

TEST(RowFsmComponent, OperatorResumeMustOutlastTheSilenceTimeout) {
  std::map<std::string, std::string> remaps = kFsmRemaps;
  remaps["resume"] = "/teleop/mode";
  expect_parameter_error("engrais::RowFsm", "{operator_resume_after: 0.25}", remaps,
                         {"'operator_resume_after'"});
}

TEST(RowFsmComponent, StopStatesEndOnTheWheelStatusWhenAsked) {
  auto remaps = kFsmRemaps;
  remaps["left_status"] = "/wheels/left/status";
  remaps["right_status"] = "/wheels/right/status";
  FsmRig f("{use_wheel_status: true, wheel_status_max_age: 0.5}", remaps);
  auto& wheels = f.rig.context("wheels");
  auto left = wheels.publisher<engrais_msgs::msg::WheelStatus>("/wheels/left/status");
  auto right = wheels.publisher<engrais_msgs::msg::WheelStatus>("/wheels/right/status");
  double t = 0.25;
  f.period(tracking_selection(composition::from_seconds(t)));
  for (int i = 0; i < 3; ++i)  // every row ends 2.5 m behind: end of row
    f.period(tracking_selection(composition::from_seconds(t += 0.25), 0.0, 0, -6.0, -2.5));
  ASSERT_EQ(f.got.states.back().state(), components::nav_state::LINEAR_STOP);
  engrais_msgs::msg::WheelStatus still;
  still.speed(0.0);
  for (int i = 0; i < 4 && f.got.states.back().state() == components::nav_state::LINEAR_STOP; ++i) {
    f.rig.run_for(milliseconds(250));
    left.publish(still);
    right.publish(still);
    f.period(tracking_selection(composition::from_seconds(t += 0.25), 0.0, 0, -6.0, -2.5));
  }
  EXPECT_EQ(f.got.states.back().state(), components::nav_state::LEFT_TURN_BEGIN);
  EXPECT_NE(f.got.states.back().reason().find("wheels <="), std::string::npos)
      << f.got.states.back().reason();
}

TEST(RowFsmComponent, BadParametersNameTheirKeyAndLine) {
  const auto& r = kFsmRemaps;
  expect_parameter_error("engrais::RowFsm", "{fsm: {lane_shift_side: 0}}", r,
                         {"test.yaml:1:", "'lane_shift_side': must be +1 or -1"});
  expect_parameter_error("engrais::RowFsm", "{fsm: {turn_merge_angle: 1.0}}", r,
                         {"> fsm: parameter 'turn_merge_angle': must be less than "
                          "turn_begin_angle"});
  expect_parameter_error("engrais::RowFsm", "{clearance: {gain: 2}}", r,
                         {"'gain': must be in (0, 1]"});
  expect_parameter_error("engrais::RowFsm", "{ratio_gain: 0}", r, {"'ratio_gain'"});
}

// --- the three together --------------------------------------------------------------------------

// The graph's navigation and the one-object facade, fed the same line sets: the same wheel
// commands and states, bit for bit, through a lane, its row end and the stop that follows.
TEST(NavigationComponents, WiredByTopicsTheyDriveExactlyAsTheNavigatorFacade) {
  testing::ComponentRig rig;
  Received got;
  got.attach(rig.context("probe"));
  auto selector = rig.make("engrais::RowSelector", "selector", "{}", kSelectorRemaps);
  auto fuzzy = rig.make("engrais::FuzzyController", "fuzzy", "{" + kFllParam + "}", kFuzzyRemaps);
  auto fsm = rig.make("engrais::RowFsm", "fsm", "{}", kFsmRemaps);
  auto front = rig.context("findlines").publisher<LineSet>("/front/lines");

  nav::NavigatorParams params;
  params.fuzzy.fll_path = navtest::kFll;
  nav::Navigator facade(params);
  std::vector<nav::NavOutput> expected;

  rig.run_for(milliseconds(100));
  for (int k = 0; k < 60; ++k) {
    // The rows slide back as if the robot drove on, and sway a little.
    const double along = k < 12 ? 0.0 : 0.15 * (k - 12);
    const auto lines = front_rows(0.05 * std::sin(0.4 * k), 0.2 - along, 3.0 - along);
    const double t = composition::to_seconds(rig.now());
    front.publish(line_set(rig.now(), lines));
    facade.add_lines(nav::LidarId::Front, t, lines);
    rig.run_for(milliseconds(250));
    expected.push_back(facade.step(0.25 * (k + 1)));
  }
  ASSERT_EQ(got.wheels.size(), expected.size());
  std::set<std::string> states;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    SCOPED_TRACE("period " + std::to_string(i));
    EXPECT_EQ(got.wheels[i].left(), expected[i].command.left);
    EXPECT_EQ(got.wheels[i].right(), expected[i].command.right);
    EXPECT_EQ(components::nav_state_name(got.states[i].state()), expected[i].nav.state);
    states.insert(expected[i].nav.state);
  }
  EXPECT_TRUE(states.count("Forward"));
  EXPECT_TRUE(states.count("LinearStop"));
  EXPECT_FALSE(got.inputs.empty());
}

}  // namespace
}  // namespace engrais
