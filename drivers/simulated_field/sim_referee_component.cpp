// engrais::SimReferee: judges a simulated run apart from the field that simulates it. It takes
// the world the simulated field describes (which field, the robot's sizes) and every physics
// step's true pose, and scores them with sim::Referee (crushed crops, lanes driven, in-lane MSE,
// obstacles touched); it watches the navigation state to end the run on End or Lost and the line
// sets' timings for the summary's findlines statistics; it writes trajectory.csv as the run goes
// and at the end summary.json, field.csv and trajectory.svg. A front end that provides a
// sim::RunRecord (composition::Services) gets the results in it. With `keep_history: false`
// nothing it holds grows with the run's length (engrais-sim, a soak): no trajectory nor findlines
// call is kept in memory, and the summary's findlines percentiles come from a histogram of 1 %
// bins.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "engrais/components/navigation_values.hpp"
#include "engrais/components/parameter_schema.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/parameter_table.hpp"
#include "engrais/drivers/simulation_type_names.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/sim/field.hpp"
#include "engrais/sim/referee.hpp"
#include "engrais/sim/run_outputs.hpp"
#include "engrais/sim/run_record.hpp"
#include "engrais/sim/shared_field.hpp"
#include "engrais/statistics/log_histogram.hpp"
#include "engrais/statistics/percentile.hpp"

namespace engrais::drivers {

namespace {

using composition::Context;
using composition::Parameters;

struct SimRefereeSettings {
  double trajectory_rate = 20.0;
  bool keep_history = true;
  std::string output_dir;
  int lanes = 0;
  std::vector<std::size_t> lanes_required;
  std::string label;
  std::vector<std::string> end_states{"End", "Lost"};
  double linger = 1.0;
  std::vector<std::string> timing_topics;
};

const composition::ParameterTable<SimRefereeSettings>& referee_table() {
  static const composition::ParameterTable<SimRefereeSettings> t = [] {
    using S = SimRefereeSettings;
    using composition::Range;
    composition::ParameterTable<S> t;
    t.number("trajectory_rate", &S::trajectory_rate, Range::above(0), "Hz",
             "trajectory samples (trajectory.csv, the drawn path) this often");
    t.flag("keep_history", &S::keep_history,
           "keep the trajectory and every findlines call in memory (false: memory stays fixed "
           "over a long run; the findlines percentiles then come from 1 % bins)");
    t.text("output_dir", &S::output_dir,
           "the run's files go here: trajectory.csv, summary.json, field.csv, trajectory.svg "
           "(none: no files)");
    // A run asked to drive fewer lanes than the field has succeeds on those lanes.
    t.integer<int>("lanes", &S::lanes, Range::at_least(0), "lanes",
                   "the run succeeds on this many lanes from the start lane (0: every lane of "
                   "the field)");
    // A lane pattern visits lanes in its own order.
    t.custom(
        "lanes_required",
        [](const Parameters& p, S& s) {
          for (const double lane : p.get<std::vector<double>>("lanes_required", {})) {
            p.check(lane >= 0 && lane < 1000 && lane == std::floor(lane), "lanes_required",
                    "must hold whole lane indices of the field, from 0");
            s.lanes_required.push_back(static_cast<std::size_t>(lane));
          }
        },
        {"lanes_required", "list of lane indices", "[]", "[0, 1000)", "",
         "the run succeeds when each of these lanes of the field (0: the start lane) was driven "
         "end to end"},
        [](const S& s) {
          std::string list;
          for (const std::size_t lane : s.lanes_required)
            list += (list.empty() ? "" : ", ") + std::to_string(lane);
          return "[" + list + "]";
        });
    t.text("label", &S::label, "the run's label in summary.json and the drawing's title");
    t.texts("end_states", &S::end_states, "navigation states that end the run");
    t.number("linger", &S::linger, Range::at_least(0), "s",
             "the run ends this long after an end state");
    t.texts("timing_topics", &S::timing_topics,
            "line set topics whose findlines timings the summary gives");
    return t;
  }();
  return t;
}

class SimRefereeComponent final : public composition::Component {
 public:
  explicit SimRefereeComponent(Context& context);
  void start() override;
  void stop() override;

 private:
  void on_world(const engrais_msgs::msg::SimWorld& world);
  void on_true_pose(const engrais_msgs::msg::TruePose& pose);
  void on_nav_state(const engrais_msgs::msg::NavState& state);
  void on_line_set(const engrais_msgs::msg::LineSet& lines);
  void apply_required_lanes();
  void finish_summary(double wall_seconds);

  Context& context_;
  std::shared_ptr<sim::RunRecord> record_;
  std::unique_ptr<sim::Referee> referee_;
  std::string profile_;
  double trajectory_rate_ = 20.0;
  std::string output_dir_;
  std::string label_;
  std::vector<std::uint8_t> end_states_;  // NavState values
  double linger_ = 1.0;
  int lanes_ = 0;
  std::vector<std::size_t> lanes_required_;
  bool ending_ = false;
  std::optional<std::uint8_t> final_state_;  // none before the first navigation state
  std::string final_reason_;
  std::size_t obstacle_stops_ = 0;
  bool in_obstacle_stop_ = false;
  bool keep_history_ = true;
  std::vector<std::pair<double, double>> calls_;
  // Every call's figures in fixed memory, for the summary whether or not calls_ keeps them.
  std::size_t call_count_ = 0;
  double call_time_sum_ = 0.0;
  double call_points_sum_ = 0.0;
  statistics::LogHistogram call_times_{1e-7, 10.0, 0.01};
  std::optional<sim::TrajectoryCsvWriter> trajectory_csv_;
  sim::ThinnedTrajectory drawn_path_;
  std::chrono::steady_clock::time_point wall_start_;
  sim::RunSummary summary_;
};

SimRefereeComponent::SimRefereeComponent(Context& context)
    : context_(context), record_(context.service<sim::RunRecord>()) {
  const SimRefereeSettings settings = referee_table().read(context.parameters());
  trajectory_rate_ = settings.trajectory_rate;
  keep_history_ = settings.keep_history;
  output_dir_ = settings.output_dir;
  lanes_ = settings.lanes;
  lanes_required_ = settings.lanes_required;
  label_ = settings.label;
  for (const auto& name : settings.end_states) {
    const auto state = navigation::fsm_state_named(name);
    context.parameters().check(
        state.has_value(), "end_states",
        "'" + name + "' is no navigation state (" + navigation::fsm_state_names() + ")");
    end_states_.push_back(components::to_message(*state));
  }
  linger_ = settings.linger;

  context.subscribe<engrais_msgs::msg::SimWorld>(
      "world",
      [this](const std::shared_ptr<const engrais_msgs::msg::SimWorld>& m) { on_world(*m); });
  context.subscribe<engrais_msgs::msg::TruePose>(
      "true_pose",
      [this](const std::shared_ptr<const engrais_msgs::msg::TruePose>& m) { on_true_pose(*m); });
  for (const auto& topic : settings.timing_topics) {
    context.subscribe<engrais_msgs::msg::LineSet>(
        topic,
        [this](const std::shared_ptr<const engrais_msgs::msg::LineSet>& m) { on_line_set(*m); });
  }
  context.subscribe<engrais_msgs::msg::NavState>(
      "nav_state",
      [this](const std::shared_ptr<const engrais_msgs::msg::NavState>& m) { on_nav_state(*m); });
}

void SimRefereeComponent::start() {
  if (!output_dir_.empty()) {
    std::filesystem::create_directories(output_dir_);
    trajectory_csv_.emplace(std::filesystem::path(output_dir_) / "trajectory.csv");
  }
  wall_start_ = std::chrono::steady_clock::now();
}

void SimRefereeComponent::on_world(const engrais_msgs::msg::SimWorld& world) {
  if (referee_) return;  // the same world again (a late-joiner's copy)
  sim::RefereeParams params;
  params.robot.wheel_radius = world.wheel_radius();
  params.robot.wheel_width = world.wheel_width();
  params.robot.track = world.track();
  params.robot.body_length = world.body_length();
  params.robot.body_width = world.body_width();
  params.trajectory_rate_hz = trajectory_rate_;
  params.keep_trajectory = keep_history_;
  profile_ = world.profile();
  try {
    // The simulated field loaded this world already: in its process the referee gets the same
    // plants, and elsewhere the same name gives the same plants.
    referee_ = std::make_unique<sim::Referee>(
        sim::load_shared_field(world.field(), world.fields_dir()), params);
  } catch (const std::exception& e) {
    context_.logger().error() << "cannot judge the run in field '" << world.field()
                              << "': " << e.what();
    context_.shutdown(1);
  }
}

void SimRefereeComponent::on_true_pose(const engrais_msgs::msg::TruePose& m) {
  if (!referee_) {
    context_.logger().warn("a true pose before the simulated world: not scored");
    return;
  }
  referee_->observe(m.time(), {m.pose().x(), m.pose().y(), m.pose().theta()});
  if (referee_->trajectory_fired()) {
    const sim::TrajectorySample& sample = referee_->last_trajectory_sample();
    if (trajectory_csv_) trajectory_csv_->add(sample);
    drawn_path_.add(sample);
  }
}

void SimRefereeComponent::on_line_set(const engrais_msgs::msg::LineSet& m) {
  const auto points = static_cast<double>(m.input_points());
  if (keep_history_) calls_.emplace_back(points, m.compute_time());
  ++call_count_;
  call_time_sum_ += m.compute_time();
  call_points_sum_ += points;
  call_times_.add(m.compute_time());
}

void SimRefereeComponent::on_nav_state(const engrais_msgs::msg::NavState& state) {
  // Each stop for an obstacle, counted where it begins: on a field without obstacles every one
  // is a false stop.
  const bool obstacle = state.reason().rfind("obstacle ", 0) == 0;
  if (obstacle && !in_obstacle_stop_) ++obstacle_stops_;
  in_obstacle_stop_ = obstacle;
  if (state.state() != final_state_) {
    final_state_ = state.state();
    final_reason_ = state.reason();
  }
  if (ending_) return;
  if (std::find(end_states_.begin(), end_states_.end(), state.state()) != end_states_.end()) {
    ending_ = true;
    context_.logger().info() << "navigation reached " << components::nav_state_name(state.state())
                             << " (" << state.reason() << "); ending the run in " << linger_
                             << " s";
    // From a timer, not from here: the physics steps of the same instant reach the referee
    // before the run ends.
    context_.timer(composition::from_seconds(std::max(linger_, 1e-3)),
                   [this] { context_.shutdown(0); });
  }
}

// A run asked to drive some lanes only (a count from the start lane, or a pattern's lanes)
// succeeds on those.
void SimRefereeComponent::apply_required_lanes() {
  sim::Score& score = summary_.score;
  const auto& driven = score.lanes_driven;
  const bool clean = score.crushed.empty() && score.obstacle_contacts.empty();
  if (lanes_ > 0 && static_cast<std::size_t>(lanes_) < driven.size()) {
    score.success =
        clean && std::all_of(driven.begin(), driven.begin() + lanes_, [](bool d) { return d; });
    summary_.notes["lanes_required"] = std::to_string(lanes_);
  }
  if (!lanes_required_.empty()) {
    std::string list;
    bool all = true;
    for (const std::size_t lane : lanes_required_) {
      all = all && lane < driven.size() && driven[lane];
      list += (list.empty() ? "" : ",") + std::to_string(lane);
    }
    score.success = clean && all;
    summary_.notes["lanes_required"] = list;
  }
}

void SimRefereeComponent::finish_summary(double wall_seconds) {
  summary_ = {};
  summary_.field = referee_->field().name;
  summary_.label = label_;
  summary_.score = referee_->score();
  apply_required_lanes();
  summary_.sim_time = referee_->time();
  summary_.wall_time = wall_seconds;
  if (!calls_.empty()) {
    std::vector<double> times, points;
    for (const auto& [n, t] : calls_) {
      points.push_back(n);
      times.push_back(t);
    }
    const auto count = static_cast<double>(calls_.size());
    summary_.extra["findlines_time_mean_s"] =
        std::accumulate(times.begin(), times.end(), 0.0) / count;
    summary_.extra["findlines_time_median_s"] = statistics::percentile(times, 0.5);
    summary_.extra["findlines_time_p99_s"] = statistics::percentile(times, 0.99);
    summary_.extra["findlines_calls"] = count;
    summary_.extra["points_per_scan_mean"] =
        std::accumulate(points.begin(), points.end(), 0.0) / count;
  } else if (call_count_ > 0) {
    const auto count = static_cast<double>(call_count_);
    summary_.extra["findlines_time_mean_s"] = call_time_sum_ / count;
    summary_.extra["findlines_time_median_s"] = call_times_.percentile(0.5);
    summary_.extra["findlines_time_p99_s"] = call_times_.percentile(0.99);
    summary_.extra["findlines_calls"] = count;
    summary_.extra["points_per_scan_mean"] = call_points_sum_ / count;
  }
  summary_.extra["obstacle_stops"] = static_cast<double>(obstacle_stops_);
  summary_.notes["profile"] = profile_;
  summary_.notes["final_state"] = final_state_ ? components::nav_state_name(*final_state_) : "";
  summary_.notes["final_reason"] = final_reason_;
}

void SimRefereeComponent::stop() {
  if (trajectory_csv_) trajectory_csv_->close();
  if (!referee_) {
    context_.logger().warn("no simulated world was published: the run is not scored");
    return;
  }
  finish_summary(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count());
  const sim::Score& score = summary_.score;
  context_.logger().info() << (score.success ? "SUCCESS" : "FAILURE") << ": lanes "
                           << score.lanes_driven_count() << "/" << score.lanes_driven.size()
                           << ", crushed " << score.crushed.size() << ", obstacles touched "
                           << score.obstacle_contacts.size() << ", MSE " << score.mse << " m^2, "
                           << summary_.sim_time << " s simulated in " << summary_.wall_time << " s";
  if (record_) {
    record_->scored = true;
    record_->summary = summary_;
    record_->trajectory = referee_->trajectory();
    record_->findlines_calls = calls_;
  }
  if (output_dir_.empty()) return;
  const std::filesystem::path dir(output_dir_);
  sim::write_summary_json(dir / "summary.json", summary_);
  // A generated field exists only in memory; its plants beside the run make a failure
  // inspectable and let the same field be driven again with --field FILE.
  sim::write_field_csv(referee_->field(), dir / "field.csv");
  const std::string title = summary_.field + (label_.empty() ? "" : " - " + label_) + " - " +
                            (score.success ? "success" : "failure");
  sim::write_trajectory_svg(dir / "trajectory.svg", referee_->field(), drawn_path_.samples(),
                            score.crushed, title);
}

}  // namespace

}  // namespace engrais::drivers

ENGRAIS_REGISTER_COMPONENT(
    engrais::drivers::SimRefereeComponent, engrais::drivers::type_names::kSimReferee,
    "the simulation's referee: scores the simulated field's true poses, ends the run when "
    "navigation ends and writes the run's files (output_dir, label, lanes, end_states)")
ENGRAIS_REGISTER_PARAMETER_TABLE(engrais::drivers::type_names::kSimReferee,
                                 engrais::drivers::referee_table)
