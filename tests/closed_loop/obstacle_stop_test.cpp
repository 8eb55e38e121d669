// The robot stops for what is in its way and goes on once it has gone: a box left in the lane and
// carried away, a person walking across the lane, a post behind the robot while it drives a lane
// backward. Each run drives a small two-lane field with the shipped simulation graph; the
// simulator scores touching an obstacle as a failure, so the run's success says "never touched".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "../support/scratch_dir.hpp"
#include "engrais/components/navigation_values.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/logger.hpp"
#include "engrais/experiments/sim_run.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/sim/obstacles.hpp"

namespace engrais::tests {
namespace {

// Every navigation state with its time, in order.
class StateLog final : public composition::Component {
 public:
  struct Entry {
    double t;
    std::string state, reason;
  };
  explicit StateLog(composition::Context& c) : context_(c) {
    c.subscribe<engrais_msgs::msg::NavState>(
        "state", [this](const std::shared_ptr<const engrais_msgs::msg::NavState>& m) {
          entries.push_back({composition::to_seconds(context_.now()),
                             components::nav_state_name(m->state()), m->reason()});
        });
  }
  std::vector<Entry> entries;

 private:
  composition::Context& context_;
};

}  // namespace
}  // namespace engrais::tests

ENGRAIS_REGISTER_COMPONENT(engrais::tests::StateLog, "test::StateLog",
                           "records every navigation state with its time")

namespace engrais::tests {
namespace {

// Three rows 1.5 m apart (the paper's engrais1 spacing), crops every 0.3 m from x = 0 to 10 m:
// lane 0 at y = 0, driven forward, lane 1 at y = 1.5, driven backward.
// narrow: three rows 1.0 m apart (engrais2's spacing: lane 1 at y = 1.0), crops every 0.15 m
// sown up to 4 cm across the row line, every seventh with a second one 3 cm after it.
void write_field(const std::filesystem::path& path, const std::string& obstacles,
                 bool narrow = false) {
  std::ofstream out(path);
  out << "x,y,kind,radius,length,width,vx,vy,t_start,t_end\n";
  if (!narrow) {
    for (int i = 0; i <= 33; ++i)
      for (const double y : {-0.75, 0.75, 2.25}) out << 0.3 * i << ',' << y << ",crop,0.02,,,,,,\n";
  } else {
    for (int i = 0; i <= 66; ++i)
      for (const double row : {-0.5, 0.5, 1.5}) {
        const double y = row + 0.04 * std::sin(2.3 * i + 4.0 * row);
        out << 0.15 * i << ',' << y << ",crop,0.02,,,,,,\n";
        if (i % 7 == 3) out << 0.15 * i + 0.03 << ',' << y + 0.06 << ",crop,0.02,,,,,,\n";
      }
  }
  out << obstacles;
}

struct ObstacleRun {
  experiments::SimRunResult result;
  std::vector<StateLog::Entry> states;
  std::shared_ptr<composition::MemorySink> log = std::make_shared<composition::MemorySink>();
};

ObstacleRun drive(const std::string& obstacles, double max_time, bool narrow = false) {
  const test_support::ScratchDir dir;
  const auto field = dir / "field.csv";
  write_field(field, obstacles, narrow);
  ObstacleRun run;
  experiments::SimRunRequest request;
  request.field = field.string();
  request.lanes = 2;
  request.max_time = max_time;
  request.log_sink = run.log;
  request.extend_graph = [](composition::GraphSpec& g) {
    composition::ComponentSpec log;
    log.name = "state_log";
    log.type = "test::StateLog";
    log.remaps = {{"state", "/nav/state"}};
    log.origin = "obstacle_stop_test";
    g.components.push_back(log);
  };
  request.after_run = [&run](composition::Host& host) {
    if (auto* log = dynamic_cast<StateLog*>(host.find_component("state_log")))
      run.states = log->entries;
  };
  run.result = experiments::run_simulation(request);
  return run;
}

// The smallest gap over the run between the robot's outline (body and wheels: 1.1 m by 0.7 m)
// and the obstacles' shapes, from the true pose at 20 Hz.
double closest_gap(const ObstacleRun& run, const std::vector<sim::Obstacle>& obstacles) {
  double gap = std::numeric_limits<double>::infinity();
  for (const auto& s : run.result.trajectory) {
    const sim::ObstacleShapes shapes = sim::obstacle_shapes(obstacles, s.t);
    const double c = std::cos(s.yaw), sn = std::sin(s.yaw);
    const auto to_robot = [&](double x, double y) {
      const double dx = x - s.x, dy = y - s.y;
      return std::pair{c * dx + sn * dy, -sn * dx + c * dy};
    };
    const auto outside = [](double u, double v) {
      return std::hypot(std::max(std::abs(u) - 0.55, 0.0), std::max(std::abs(v) - 0.35, 0.0));
    };
    for (const auto& k : shapes.circles) {
      const auto [u, v] = to_robot(k.x, k.y);
      gap = std::min(gap, outside(u, v) - k.r);
    }
    for (const auto& b : shapes.boxes) {
      // The box's outline sampled every centimetre: exact enough for a gap of decimetres.
      for (double x = b.x_min; x <= b.x_max + 1e-9; x += 0.01)
        for (const double y : {b.y_min, b.y_max}) {
          const auto [u, v] = to_robot(x, y);
          gap = std::min(gap, outside(u, v));
        }
      for (double y = b.y_min; y <= b.y_max + 1e-9; y += 0.01)
        for (const double x : {b.x_min, b.x_max}) {
          const auto [u, v] = to_robot(x, y);
          gap = std::min(gap, outside(u, v));
        }
    }
  }
  return gap;
}

// Periods whose reason names an obstacle stop: their first and last time.
struct Stop {
  double from = -1.0, to = -1.0;
  std::string reason;
};

std::vector<Stop> obstacle_stops(const ObstacleRun& run, const std::string& side) {
  std::vector<Stop> stops;
  bool in = false;
  for (const auto& e : run.states) {
    const bool now = e.reason.rfind("obstacle " + side, 0) == 0;
    if (now && !in) stops.push_back({e.t, e.t, e.reason});
    if (now) stops.back().to = e.t;
    in = now;
  }
  return stops;
}

// Where the robot stood still during a stop: it travelled less than 2 cm from 1 s after the stop
// began until it ended.
double travel_between(const ObstacleRun& run, double from, double to) {
  double x0 = 0, y0 = 0, most = 0;
  bool first = true;
  for (const auto& s : run.result.trajectory) {
    if (s.t < from || s.t > to) continue;
    if (first) x0 = s.x, y0 = s.y, first = false;
    most = std::max(most, std::hypot(s.x - x0, s.y - y0));
  }
  return most;
}

void expect_finished(const ObstacleRun& run) {
  const auto& score = run.result.summary.score;
  EXPECT_TRUE(score.success) << "lanes " << score.lanes_driven_count() << ", crushed "
                             << score.crushed.size() << ", obstacles touched "
                             << score.obstacle_contacts.size();
  EXPECT_TRUE(score.obstacle_contacts.empty());
  EXPECT_EQ(run.result.summary.notes.at("final_state"), "End");
}

sim::Obstacle box(double x, double y, double size, double t_end) {
  sim::Obstacle o;
  o.kind = sim::ObstacleKind::box, o.x = x, o.y = y, o.length = o.width = size;
  o.radius = 0.5 * size, o.t_end = t_end;
  return o;
}

TEST(ObstacleStop, ABoxInTheLaneStopsTheRobotUntilItIsCarriedAway) {
  // 0.3 m box in the middle of lane 0, carried away at t = 60 s.
  const std::vector<sim::Obstacle> obstacles{box(5.0, 0.0, 0.3, 60.0)};
  const ObstacleRun run = drive("5.0,0.0,box,0.15,0.3,0.3,,,0,60\n", 320.0);
  const auto stops = obstacle_stops(run, "ahead");
  ASSERT_EQ(stops.size(), 1U);
  // Named as an object about as wide as the box's face (the lidar sees it from one side).
  double width = 0.0;
  ASSERT_EQ(std::sscanf(stops[0].reason.c_str(), "obstacle ahead: object %lf m wide", &width), 1)
      << stops[0].reason;
  EXPECT_GE(width, 0.2) << stops[0].reason;
  EXPECT_LE(width, 0.35) << stops[0].reason;
  EXPECT_LT(stops[0].from, 60.0);
  // It waited for the box and then the 2 s of clear corridor, standing still meanwhile.
  EXPECT_GE(stops[0].to, 60.0);
  EXPECT_LE(stops[0].to, 63.0);
  EXPECT_LT(travel_between(run, stops[0].from + 1.0, stops[0].to), 0.02);
  const double gap = closest_gap(run, obstacles);
  EXPECT_GE(gap, 0.3) << "closest approach " << gap << " m";
  RecordProperty("closest_gap_m", std::to_string(gap));
  std::printf("box: stopped at %.1f s, resumed at %.1f s, closest gap %.3f m\n", stops[0].from,
              stops[0].to, gap);
  expect_finished(run);
  EXPECT_TRUE(run.log->contains("obstacle ahead"));
}

TEST(ObstacleStop, APersonWalkingAcrossTheLaneStopsTheRobotWhichThenGoesOn) {
  // Two 0.12 m legs walking at 0.3 m/s across both lanes at x = 6 m, from beside row 0 to
  // beyond row 2, while the robot comes up lane 0.
  sim::Obstacle person;
  person.kind = sim::ObstacleKind::person, person.x = 6.0, person.y = -1.5, person.radius = 0.06;
  person.vy = 0.3, person.t_start = 20.0, person.t_end = 35.0;
  const ObstacleRun run = drive("6.0,-1.5,person,0.06,,,0,0.3,20,35\n", 300.0);
  const auto stops = obstacle_stops(run, "ahead");
  ASSERT_GE(stops.size(), 1U);
  // Walking across the robot's view one leg often hides the other: a leg alone is wider than a
  // stem, and a stride shows both.
  bool legs = false;
  for (const auto& e : run.states)
    legs = legs || e.reason.find("person (two legs)") != std::string::npos;
  // A leg (0.12 m) reads 0.09-0.12 m: an object, or with the other leg a person.
  EXPECT_TRUE(stops[0].reason.find("object 0.1") != std::string::npos ||
              stops[0].reason.find("object 0.09") != std::string::npos ||
              stops[0].reason.find("person (two legs)") != std::string::npos)
      << stops[0].reason;
  // Stopped while the person was in the lane (|y| < 0.75 from t = 22.5 to 27.5 s), on again
  // 2 s after the corridor cleared.
  EXPECT_GT(stops[0].from, 20.0);
  EXPECT_LT(stops.back().to, 32.0);
  std::printf("person: legs seen as a pair in some period: %s\n", legs ? "yes" : "no");
  const double gap = closest_gap(run, {person});
  EXPECT_GE(gap, 0.3) << "closest approach " << gap << " m";
  std::printf("person: stopped at %.1f s, resumed at %.1f s, closest gap %.3f m\n", stops[0].from,
              stops.back().to, gap);
  expect_finished(run);
}

TEST(ObstacleStop, APostBehindTheRobotStopsItWhileItDrivesBackward) {
  // Lane 1 is driven backward (toward x = 0, from t = 123 s): a 0.1 m post in it, carried away
  // at t = 230 s.
  const std::vector<sim::Obstacle> obstacles{[] {
    sim::Obstacle o;
    o.kind = sim::ObstacleKind::post, o.x = 4.0, o.y = 1.5, o.radius = 0.05, o.t_end = 230.0;
    return o;
  }()};
  const ObstacleRun run = drive("4.0,1.5,post,0.05,,,,,0,230\n", 400.0);
  const auto stops = obstacle_stops(run, "behind");
  // Known defect: a 0.10 m post read while standing still can measure just under the 0.09 m
  // stem width for the 2 s of clear_time, so the stop may end for one period and begin again
  // (0.25 s). Until the corridor keeps an object it has stopped for, a second stop is allowed
  // as long as the robot stays put between them and clear of the post.
  ASSERT_GE(stops.size(), 1U);
  ASSERT_LE(stops.size(), 2U);
  EXPECT_LT(stops[0].from, 230.0);
  EXPECT_GE(stops.back().to, 230.0);
  EXPECT_LT(travel_between(run, stops[0].from + 1.0, stops.back().to), 0.05);
  const double gap = closest_gap(run, obstacles);
  EXPECT_GE(gap, 0.3) << "closest approach " << gap << " m";
  std::printf("post behind: stopped at %.1f s, resumed at %.1f s, closest gap %.3f m\n",
              stops[0].from, stops.back().to, gap);
  expect_finished(run);
  EXPECT_TRUE(obstacle_stops(run, "ahead").empty());
}

// A person standing among the plants of lane 0's left row, facing across the rows (legs 0.2 m
// apart along them) with the legs' inner edges 0.31 m from the lane centre: inside the wheels'
// outer edges (0.35 m), so the robot must stop; at t = 50 s they walk away across the field.
TEST(ObstacleStop, APersonOnARowLineReachingTheWheelsStopsTheRobot) {
  sim::Obstacle person;
  person.kind = sim::ObstacleKind::person, person.x = 5.0, person.y = 0.37, person.radius = 0.06;
  person.vy = 0.5, person.t_start = 50.0, person.t_end = 54.0;
  const ObstacleRun run = drive("5.0,0.37,person,0.06,,,0,0.5,50,54\n", 300.0, true);
  const auto stops = obstacle_stops(run, "ahead");
  ASSERT_GE(stops.size(), 1U);
  EXPECT_LT(stops[0].from, 50.0);
  EXPECT_GE(stops.back().to, 50.0);
  EXPECT_LT(stops.back().to, 60.0);
  const double gap = closest_gap(run, {person});
  EXPECT_GE(gap, 0.3) << "closest approach " << gap << " m";
  std::printf("person on a row line: stopped at %.1f s, resumed at %.1f s, closest gap %.3f m\n",
              stops[0].from, stops.back().to, gap);
  expect_finished(run);
}

// The same person 10 cm further out (inner edges 0.41 m from the lane centre) stands beside the
// wheels among the row's plants, reaching into the corridor's margin when the robot drives a
// centimetre or two toward them: the robot drives past without stopping and without touching.
TEST(ObstacleStop, APersonOnARowLineBesideTheWheelsAndTheNarrowRowsStopNothing) {
  sim::Obstacle person;
  person.kind = sim::ObstacleKind::person, person.x = 5.0, person.y = 0.47, person.radius = 0.06;
  const ObstacleRun run = drive("5.0,0.47,person,0.06,,,0,0,0,0\n", 300.0, true);
  EXPECT_TRUE(obstacle_stops(run, "ahead").empty()) << obstacle_stops(run, "ahead")[0].reason;
  EXPECT_TRUE(obstacle_stops(run, "behind").empty());
  const double gap = closest_gap(run, {person});
  EXPECT_GT(gap, 0.0);
  std::printf("person beside the wheels: closest gap %.3f m\n", gap);
  expect_finished(run);
}

TEST(ObstacleStop, WithoutObstaclesTheSmallFieldIsDrivenWithoutAStop) {
  const ObstacleRun run = drive("", 300.0);  // measured: End at 201 s
  EXPECT_TRUE(obstacle_stops(run, "ahead").empty());
  EXPECT_TRUE(obstacle_stops(run, "behind").empty());
  expect_finished(run);
}

}  // namespace
}  // namespace engrais::tests
