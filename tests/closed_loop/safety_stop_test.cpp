// The robot never drives blind: silent lidars, absurd line sets and a field with nothing to follow
// all stop it with a logged reason. Each runs the shipped simulation graph (launch_cfg/sim.yaml)
// with test components spliced in.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>

#include <yaml-cpp/yaml.h>

#include "../support/scratch_dir.hpp"
#include "engrais/components/navigation_values.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/graph.hpp"
#include "engrais/composition/host.hpp"
#include "engrais/msgs/engrais_msgs.hpp"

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

// Publishes line sets whose lines are NaN or infinite, as a corrupt findlines would (in its
// lidar's frame, `frame_id`, as findlines keeps the scan's).
class AbsurdLines final : public composition::Component {
 public:
  explicit AbsurdLines(Context& c)
      : context_(c), frame_id_(c.parameters().get<std::string>("frame_id", "")) {
    out_ = c.publisher<engrais_msgs::msg::LineSet>("out");
    c.timer(composition::from_seconds(0.025), [this] {
      engrais_msgs::msg::LineSet set;
      set.header().stamp(composition::to_stamp(context_.now()));
      set.header().frame_id(frame_id_);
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
  std::string frame_id_;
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

// The shipped simulation graph on `field` for `duration` seconds, ending only at End (a Lost
// robot must stay still, not end the run), with the probe added.
composition::GraphSpec shipped_graph(const std::string& field, double duration) {
  composition::GraphSpec g = composition::load_graph(ENGRAIS_LAUNCH_CFG_DIR "/sim.yaml");
  g.duration = composition::from_seconds(duration);
  composition::ComponentSpec* sim = g.find_component("field");
  EXPECT_NE(sim, nullptr) << "sim.yaml has no component 'field'";
  if (sim != nullptr) sim->parameters["field"] = field;
  composition::ComponentSpec* referee = g.find_component("referee");
  EXPECT_NE(referee, nullptr) << "sim.yaml has no component 'referee'";
  if (referee != nullptr) referee->parameters["end_states"] = YAML::Load("[End]");
  composition::ComponentSpec probe;
  probe.name = "probe";
  probe.type = "test::Probe";
  probe.remaps = {{"state", "/nav/state"}, {"truth", "/sim/truth"}};
  probe.origin = "safety_stop_test";
  g.components.push_back(probe);
  return g;
}

// Sends each findlines' lines through a LineGate that cuts them at `cut_at` seconds.
void gate_the_lines(composition::GraphSpec& g, double cut_at) {
  for (const std::string side : {"front", "back"}) {
    composition::ComponentSpec* findlines = g.find_component("findlines_" + side);
    ASSERT_NE(findlines, nullptr) << "sim.yaml has no findlines_" << side;
    findlines->remaps["lines"] = "/" + side + "/raw_lines";
    composition::ComponentSpec gate;
    gate.name = "gate_" + side;
    gate.type = "test::LineGate";
    gate.parameters = YAML::Load("{cut_at: " + std::to_string(cut_at) + "}");
    gate.remaps = {{"in", "/" + side + "/raw_lines"}, {"out", "/" + side + "/lines"}};
    gate.origin = "safety_stop_test";
    g.components.push_back(gate);
  }
}

struct GraphRun {
  std::shared_ptr<composition::MemorySink> log = std::make_shared<composition::MemorySink>();
  std::unique_ptr<composition::Host> host;
  Probe* probe = nullptr;
};

// Builds the host; the caller asserts that the probe is there before running it.
GraphRun make_run(composition::GraphSpec graph) {
  GraphRun run;
  composition::HostOptions options;
  options.log_sink = run.log;
  run.host = std::make_unique<composition::Host>(std::move(graph), options);
  run.probe = dynamic_cast<Probe*>(run.host->find_component("probe"));
  return run;
}

struct Travel {
  std::size_t poses = 0;  // true poses stamped at or after t0
  double distance = 0.0;  // farthest of them from the first
};

Travel travel_after(const Probe& probe, double t0) {
  std::optional<engrais_msgs::msg::Pose2DStamped> first;
  Travel travel;
  for (const auto& p : probe.poses) {
    if (composition::to_seconds(composition::from_stamp(p.header().stamp())) < t0) continue;
    ++travel.poses;
    if (first)
      travel.distance = std::max(travel.distance, std::hypot(p.pose().x() - first->pose().x(),
                                                             p.pose().y() - first->pose().y()));
    if (!first) first = p;
  }
  return travel;
}

// From t0 to the end of the run (`duration`) the robot moved less than `limit`, and the true pose
// was sampled all along (the field publishes it at 20 Hz): no sample is no proof of standing still.
void expect_still_after(const Probe& probe, double t0, double duration, double limit) {
  const Travel travel = travel_after(probe, t0);
  EXPECT_GE(static_cast<double>(travel.poses), 0.9 * 20.0 * (duration - t0))
      << "too few true poses after " << t0 << " s: the run ended early or the probe missed them";
  EXPECT_LT(travel.distance, limit);
}

TEST(SafetyStop, LidarSilenceStopsTheRobotWithAReason) {
  composition::GraphSpec graph = shipped_graph("engrais1", 45.0);
  gate_the_lines(graph, 30.0);
  GraphRun run = make_run(std::move(graph));
  ASSERT_NE(run.probe, nullptr);
  run.host->run();
  // It was driving before the cut...
  ASSERT_FALSE(run.probe->poses.empty());
  double x_at_cut = 0.0;
  for (const auto& p : run.probe->poses) {
    if (composition::to_seconds(composition::from_stamp(p.header().stamp())) <= 30.0)
      x_at_cut = p.pose().x();
  }
  EXPECT_GT(x_at_cut, 1.0);
  // ...and once 0.5 s of silence (plus the wheels' response) has passed it does not move.
  expect_still_after(*run.probe, 31.5, 45.0, 0.01);
  EXPECT_TRUE(run.log->contains("lidar silence"));
  ASSERT_TRUE(run.probe->last_state);
  EXPECT_NE(run.probe->last_state->reason().find("lidar silence"), std::string::npos);
}

TEST(SafetyStop, AbsurdLineSetsAreRejectedAndTheRobotStaysStill) {
  composition::GraphSpec graph = shipped_graph("engrais1", 10.0);
  // Corrupt line sets instead of the findlines' ones.
  for (const std::string side : {"front", "back"}) {
    composition::ComponentSpec* findlines = graph.find_component("findlines_" + side);
    ASSERT_NE(findlines, nullptr);
    findlines->type = "test::AbsurdLines";
    findlines->parameters = YAML::Load("{frame_id: sick_" + side + "_link}");
    findlines->remaps = {{"out", "/" + side + "/lines"}};
  }
  GraphRun run = make_run(std::move(graph));
  ASSERT_NE(run.probe, nullptr);
  run.host->run();
  expect_still_after(*run.probe, 0.0, 10.0, 0.005);
  EXPECT_TRUE(run.log->contains("non-finite"));
  ASSERT_TRUE(run.probe->last_state);
  EXPECT_EQ(run.probe->last_state->state(), components::nav_state::INITIAL);
}

TEST(SafetyStop, AFieldWithNothingToFollowNeverStartsTheRobot) {
  // Crops exist (a field needs some) but far beyond the lidars' 4 m: nothing to follow.
  const test_support::ScratchDir dir;
  const auto path = dir / "far_field.csv";
  {
    std::ofstream out(path);
    out << "x,y,kind,radius\n";
    for (int i = 0; i < 20; ++i)
      out << 50.0 + 0.3 * i << ",-0.75,crop,0.02\n" << 50.0 + 0.3 * i << ",0.75,crop,0.02\n";
  }
  GraphRun run = make_run(shipped_graph(path.string(), 10.0));
  ASSERT_NE(run.probe, nullptr);
  run.host->run();
  expect_still_after(*run.probe, 0.0, 10.0, 0.005);
  ASSERT_TRUE(run.probe->last_state);
  EXPECT_EQ(run.probe->last_state->state(), components::nav_state::INITIAL);
  EXPECT_FALSE(run.probe->last_state->reason().empty());
}

}  // namespace
}  // namespace engrais::tests

namespace engrais::tests {
namespace {

TEST(SafetyStop, OneLidarLostTheRobotGoesOnWithTheOtherAtReducedSpeed) {
  composition::GraphSpec graph = shipped_graph("engrais1", 60.0);
  // Only the front lidar's line sets stop, at 20 s.
  composition::ComponentSpec* findlines = graph.find_component("findlines_front");
  ASSERT_NE(findlines, nullptr);
  findlines->remaps["lines"] = "/front/raw_lines";
  composition::ComponentSpec gate;
  gate.name = "gate_front";
  gate.type = "test::LineGate";
  gate.parameters = YAML::Load("{cut_at: 20.0}");
  gate.remaps = {{"in", "/front/raw_lines"}, {"out", "/front/lines"}};
  gate.origin = "safety_stop_test";
  graph.components.push_back(gate);
  GraphRun run = make_run(std::move(graph));
  ASSERT_NE(run.probe, nullptr);
  run.host->run();
  EXPECT_TRUE(run.log->contains("front lidar lost"));
  EXPECT_TRUE(run.log->contains("continuing on the back lidar at 50 % speed"));
  EXPECT_FALSE(run.log->contains("lidar silence")) << "the back lidar's line sets still come";
  // Still driving, at about half the speed: distance over 10 s before the cut and after it.
  const auto x_at = [&](double t) {
    double x = 0.0;
    for (const auto& p : run.probe->poses)
      if (composition::to_seconds(composition::from_stamp(p.header().stamp())) <= t)
        x = p.pose().x();
    return x;
  };
  const double before = x_at(20.0) - x_at(10.0);
  const double after = x_at(35.0) - x_at(25.0);
  std::printf("one lidar lost: %.2f m in the 10 s before, %.2f m in 10 s after\n", before, after);
  EXPECT_GT(before, 1.5);
  EXPECT_GT(after, 0.3 * before);
  EXPECT_LT(after, 0.7 * before);
  ASSERT_TRUE(run.probe->last_state);
  EXPECT_EQ(run.probe->last_state->state(), components::nav_state::FORWARD);
}

}  // namespace
}  // namespace engrais::tests
