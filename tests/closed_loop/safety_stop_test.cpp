// The robot never drives blind: silent lidars, absurd line sets and a field with nothing to follow
// all stop it with a logged reason.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "engrais/composition/component.hpp"
#include "engrais/composition/graph.hpp"
#include "engrais/composition/host.hpp"

namespace engrais::tests {
namespace {

using composition::Context;

// Forwards line sets until `cut_at` seconds of graph time, then drops them: a lidar pipeline
// that dies in the middle of a lane.
class LineGate final : public composition::Component {
 public:
  explicit LineGate(Context& c) : context_(c), cut_at_(c.parameters().get<double>("cut_at", 1e9)) {
    out_ = c.publisher<engrais_msgs::msg::LineSet>("out");
    c.subscribe<engrais_msgs::msg::LineSet>(
        "in", [this](const std::shared_ptr<const engrais_msgs::msg::LineSet>& m) {
          if (composition::to_seconds(context_.now()) < cut_at_) out_.publish(m);
        });
  }

 private:
  Context& context_;
  double cut_at_;
  composition::Publisher<engrais_msgs::msg::LineSet> out_;
};

// Publishes line sets whose lines are NaN or infinite, as a corrupt findlines would.
class AbsurdLines final : public composition::Component {
 public:
  explicit AbsurdLines(Context& c) : context_(c) {
    out_ = c.publisher<engrais_msgs::msg::LineSet>("out");
    c.timer(composition::from_seconds(0.025), [this] {
      engrais_msgs::msg::LineSet set;
      set.header().stamp(composition::to_stamp(context_.now()));
      engrais_msgs::msg::LineModel nan_line, inf_line;
      nan_line.slope(std::numeric_limits<double>::quiet_NaN());
      nan_line.intercept(0.75);
      inf_line.slope(0.0);
      inf_line.intercept(std::numeric_limits<double>::infinity());
      set.lines().push_back(nan_line);
      set.lines().push_back(inf_line);
      out_.publish(std::move(set));
    });
  }

 private:
  Context& context_;
  composition::Publisher<engrais_msgs::msg::LineSet> out_;
};

// Keeps the last navigation state and every true pose.
class Probe final : public composition::Component {
 public:
  explicit Probe(Context& c) {
    c.subscribe<engrais_msgs::msg::NavState>(
        "state",
        [this](const std::shared_ptr<const engrais_msgs::msg::NavState>& m) { last_state = m; });
    c.subscribe<engrais_msgs::msg::Pose2DStamped>(
        "truth", [this](const std::shared_ptr<const engrais_msgs::msg::Pose2DStamped>& m) {
          poses.push_back(*m);
        });
  }
  std::shared_ptr<const engrais_msgs::msg::NavState> last_state;
  std::vector<engrais_msgs::msg::Pose2DStamped> poses;
};

}  // namespace
}  // namespace engrais::tests

ENGRAIS_REGISTER_COMPONENT(engrais::tests::LineGate, "test::LineGate",
                           "forwards line sets until cut_at")
ENGRAIS_REGISTER_COMPONENT(engrais::tests::AbsurdLines, "test::AbsurdLines",
                           "publishes NaN/inf lines")
ENGRAIS_REGISTER_COMPONENT(engrais::tests::Probe, "test::Probe", "records nav state and true poses")

namespace engrais::tests {
namespace {

std::string pipeline(const std::string& side) {
  return "  - {name: filter_" + side +
         ", type: engrais::LidarFilter, parameters: {annulus: {r_min: 0.15}}, remap: {scan: /" +
         side + "/scan, points: /" + side + "/points}}\n" + "  - {name: findlines_" + side +
         ", type: engrais::Findlines, parameters: {algorithm: rgop}, remap: {points: /" + side +
         "/points, lines: /" + side + "/raw_lines}}\n";
}

struct GraphRun {
  std::shared_ptr<composition::MemorySink> log = std::make_shared<composition::MemorySink>();
  std::unique_ptr<composition::Host> host;
  Probe* probe = nullptr;
};

GraphRun run_graph(const std::string& middle, const std::string& field, double duration) {
  const std::string yaml =
      "graph: {name: safety, seed: 3, clock: virtual, duration: " + std::to_string(duration) +
      "}\n"
      "components:\n"
      "  - name: field\n"
      "    type: engrais::SimulatedField\n"
      "    parameters: {field: '" +
      field +
      "', end_states: [End]}\n"
      "    remap: {front_scan: /front/scan, back_scan: /back/scan, wheel_command: /wheels/command, "
      "truth: /sim/truth, "
      "nav_state: /nav/state}\n" +
      middle +
      "  - name: selector\n"
      "    type: engrais::RowSelector\n"
      "    remap: {front_lines: /front/lines, back_lines: /back/lines, selection: /nav/selection, "
      "lane_shift: /nav/lane_shift}\n"
      "  - {name: fuzzy, type: engrais::FuzzyController, remap: {inputs: /nav/control_inputs, "
      "command: /nav/lane_command}}\n"
      "  - name: fsm\n"
      "    type: engrais::RowFsm\n"
      "    remap: {selection: /nav/selection, control_inputs: /nav/control_inputs, lane_command: "
      "/nav/lane_command, lane_shift: /nav/lane_shift, wheel_command: /wheels/command, state: "
      "/nav/state}\n"
      "  - {name: probe, type: test::Probe, remap: {state: /nav/state, truth: /sim/truth}}\n";
  GraphRun run;
  composition::HostOptions options;
  options.log_sink = run.log;
  run.host =
      std::make_unique<composition::Host>(composition::parse_graph(yaml, "safety.yaml"), options);
  run.probe = dynamic_cast<Probe*>(run.host->find_component("probe"));
  EXPECT_NE(run.probe, nullptr);
  run.host->run();
  return run;
}

double travelled_after(const Probe& probe, double t0) {
  std::optional<engrais_msgs::msg::Pose2DStamped> first;
  double distance = 0.0;
  for (const auto& p : probe.poses) {
    if (composition::to_seconds(composition::from_stamp(p.header().stamp())) < t0) continue;
    if (first)
      distance = std::max(
          distance, std::hypot(p.pose().x() - first->pose().x(), p.pose().y() - first->pose().y()));
    if (!first) first = p;
  }
  return distance;
}

TEST(SafetyStop, LidarSilenceStopsTheRobotWithAReason) {
  const std::string middle =
      pipeline("front") + pipeline("back") +
      "  - {name: gate_front, type: test::LineGate, parameters: {cut_at: 30.0}, remap: {in: "
      "/front/raw_lines, out: /front/lines}}\n"
      "  - {name: gate_back, type: test::LineGate, parameters: {cut_at: 30.0}, remap: {in: "
      "/back/raw_lines, out: /back/lines}}\n";
  GraphRun run = run_graph(middle, "engrais1", 45.0);
  // It was driving before the cut...
  ASSERT_FALSE(run.probe->poses.empty());
  double x_at_cut = 0.0;
  for (const auto& p : run.probe->poses) {
    if (composition::to_seconds(composition::from_stamp(p.header().stamp())) <= 30.0)
      x_at_cut = p.pose().x();
  }
  EXPECT_GT(x_at_cut, 1.0);
  // ...and once 0.5 s of silence (plus the wheels' response) has passed it does not move.
  EXPECT_LT(travelled_after(*run.probe, 31.5), 0.01);
  EXPECT_TRUE(run.log->contains("lidar silence"));
  ASSERT_TRUE(run.probe->last_state);
  EXPECT_NE(run.probe->last_state->reason().find("lidar silence"), std::string::npos);
}

TEST(SafetyStop, AbsurdLineSetsAreRejectedAndTheRobotStaysStill) {
  const std::string middle =
      "  - {name: absurd_front, type: test::AbsurdLines, remap: {out: /front/lines}}\n"
      "  - {name: absurd_back, type: test::AbsurdLines, remap: {out: /back/lines}}\n";
  GraphRun run = run_graph(middle, "engrais1", 10.0);
  EXPECT_LT(travelled_after(*run.probe, 0.0), 0.005);
  EXPECT_TRUE(run.log->contains("non-finite"));
  ASSERT_TRUE(run.probe->last_state);
  EXPECT_EQ(run.probe->last_state->state(), "Initial");
}

TEST(SafetyStop, AFieldWithNothingToFollowNeverStartsTheRobot) {
  // Crops exist (a field needs some) but far beyond the lidars' 4 m: nothing to follow.
  const auto path = std::filesystem::temp_directory_path() / "engrais_far_field.csv";
  {
    std::ofstream out(path);
    out << "x,y,kind,radius\n";
    for (int i = 0; i < 20; ++i)
      out << 50.0 + 0.3 * i << ",-0.75,crop,0.02\n" << 50.0 + 0.3 * i << ",0.75,crop,0.02\n";
  }
  GraphRun run = run_graph(pipeline("front") + pipeline("back") +
                               "  - {name: gate_front, type: test::LineGate, remap: {in: "
                               "/front/raw_lines, out: /front/lines}}\n"
                               "  - {name: gate_back, type: test::LineGate, remap: {in: "
                               "/back/raw_lines, out: /back/lines}}\n",
                           path.string(), 10.0);
  EXPECT_LT(travelled_after(*run.probe, 0.0), 0.005);
  ASSERT_TRUE(run.probe->last_state);
  EXPECT_EQ(run.probe->last_state->state(), "Initial");
  EXPECT_FALSE(run.probe->last_state->reason().empty());
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace engrais::tests
