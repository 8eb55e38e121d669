#include "engrais/drivers/simulated_field.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>

#include "engrais/components/conversions.hpp"
#include "engrais/composition/data_path.hpp"
#include "engrais/sim/profile.hpp"
#include "engrais/statistics/percentile.hpp"

namespace engrais::drivers {

using composition::Context;
using composition::Parameters;

namespace {

sim::LidarParams read_lidar(const Parameters& p, sim::LidarParams l) {
  l.frame_id = p.get<std::string>("frame_id", l.frame_id);
  l.mount.x = p.get<double>("x", l.mount.x);
  l.mount.y = p.get<double>("y", l.mount.y);
  l.mount.yaw = p.get<double>("yaw", l.mount.yaw);
  l.angle_min = p.get<double>("angle_min", l.angle_min);
  l.angle_max = p.get<double>("angle_max", l.angle_max);
  l.beam_count = p.get<int>("beams", l.beam_count);
  l.range_min = p.get<double>("range_min", l.range_min);
  l.range_max = p.get<double>("range_max", l.range_max);
  l.rate_hz = p.get<double>("rate", l.rate_hz);
  l.noise_sigma = p.get<double>("noise_sigma", l.noise_sigma);
  l.dropout_probability = p.get<double>("dropout_probability", l.dropout_probability);
  return l;
}

sim::RobotParams read_robot(const Parameters& p, sim::RobotParams r) {
  r.wheel_radius = p.get<double>("wheel_radius", r.wheel_radius);
  r.wheel_width = p.get<double>("wheel_width", r.wheel_width);
  r.track = p.get<double>("track", r.track);
  r.body_length = p.get<double>("body_length", r.body_length);
  r.body_width = p.get<double>("body_width", r.body_width);
  r.max_wheel_accel = p.get<double>("max_wheel_accel", r.max_wheel_accel);
  r.time_constant = p.get<double>("time_constant", r.time_constant);
  r.max_wheel_speed = p.get<double>("max_wheel_speed", r.max_wheel_speed);
  r.slip_mean = p.get<double>("slip_mean", r.slip_mean);
  r.slip_sigma = p.get<double>("slip_sigma", r.slip_sigma);
  r.slip_correlation_time = p.get<double>("slip_correlation_time", r.slip_correlation_time);
  r.command_resolution = p.get<double>("command_resolution", r.command_resolution);
  r.command_noise_sigma = p.get<double>("command_noise_sigma", r.command_noise_sigma);
  r.odometry_resolution = p.get<double>("odometry_resolution", r.odometry_resolution);
  return r;
}

sim::MountError read_mount_error(const Parameters& p, sim::MountError e) {
  e.offset = p.get<double>("offset", e.offset);
  e.yaw = p.get<double>("yaw", e.yaw);
  return e;
}

// The fields the Ez-Wheel bridge fills, from the simulated wheel.
engrais_msgs::msg::WheelStatus wheel_status(composition::Time now, const std::string& wheel,
                                            double speed) {
  engrais_msgs::msg::WheelStatus m;
  m.header(components::make_header(now, wheel + "_wheel"));
  m.wheel(wheel);
  m.speed(speed);
  // The simulated wheels have no battery: NaN is what the bridge sends for a value the wheel did
  // not report (and always for the voltage, which the Ez-Wheel does not report at all).
  m.battery_voltage(std::nan(""));
  m.battery_percent(std::nan(""));
  m.status_bits(0u);  // no wheel structure data
  return m;
}

// The graph parameter behind a sim::Simulation constructor's message, which names its field.
std::string parameter_at_fault(const std::string& message) {
  for (const auto& [field, parameter] :
       {std::pair{"RobotParams", "robot"}, std::pair{"LidarParams", "lidars"},
        std::pair{"mount_error", "mount_error"},
        std::pair{"wheel_status_rate", "wheel_status_rate"},
        std::pair{"trajectory_rate", "trajectory_rate"}}) {
    if (message.find(field) != std::string::npos) return parameter;
  }
  return "physics_rate";
}

}  // namespace

SimulatedFieldComponent::SimulatedFieldComponent(Context& context) : context_(context) {
  const Parameters& p = context.parameters();
  const auto field_name = p.require<std::string>("field");
  const auto fields_dir =
      p.get<std::string>("fields_dir", composition::data_path("launch_cfg/fields").string());
  sim::Field field;
  try {
    field = sim::load_field(field_name, fields_dir);
  } catch (const std::exception& e) {
    p.fail("field", e.what());
  }
  sim::SimulationParams params;
  params.physics_rate_hz = p.get<double>("physics_rate", params.physics_rate_hz);
  params.trajectory_rate_hz = p.get<double>("trajectory_rate", params.trajectory_rate_hz);
  keep_history_ = p.get<bool>("keep_history", true);
  params.keep_trajectory = keep_history_;
  params.wheel_status_rate_hz = p.get<double>("wheel_status_rate", params.wheel_status_rate_hz);
  params.seed = p.get<std::uint64_t>("seed", context.seed());
  const Parameters start = p.child("start");
  params.start = {start.get<double>("x", 0.0), start.get<double>("y", 0.0),
                  start.get<double>("yaw", 0.0)};
  // The profile sets the world's imperfections; the graph's own values then override them one
  // by one.
  profile_ = p.get<std::string>("profile", "realistic");
  try {
    sim::apply_profile(profile_, params);
  } catch (const std::invalid_argument& e) {
    p.fail("profile", e.what());
  }
  params.robot = read_robot(p.child("robot"), params.robot);
  params.mount_error = read_mount_error(p.child("mount_error"), params.mount_error);
  const Parameters lidars = p.child("lidars");
  params.lidars = {read_lidar(lidars.child("front"), params.lidars.at(0)),
                   read_lidar(lidars.child("back"), params.lidars.at(1))};
  output_dir_ = p.get<std::string>("output_dir", "");
  // A run asked to drive fewer lanes than the field has succeeds on those lanes.
  lanes_ = p.get<int>("lanes", 0);
  p.check(lanes_ >= 0, "lanes", "must be >= 0 (0: every lane of the field)");
  // A lane pattern visits lanes in its own order: the run succeeds when each of these (lane
  // indices of the field, 0 = the start lane) was driven end to end.
  for (const double lane : p.get<std::vector<double>>("lanes_required", {})) {
    p.check(lane >= 0 && lane < 1000 && lane == std::floor(lane), "lanes_required",
            "must hold whole lane indices of the field, from 0");
    lanes_required_.push_back(static_cast<std::size_t>(lane));
  }
  label_ = p.get<std::string>("label", "");
  end_states_ = p.get<std::vector<std::string>>("end_states", {"End", "Lost"});
  linger_ = p.get<double>("linger", 1.0);
  command_timeout_ = p.get<double>("command_timeout", 0.0);
  p.check(command_timeout_ >= 0 && std::isfinite(command_timeout_), "command_timeout",
          "must be >= 0 seconds (0: the wheels keep the last command)");
  p.check(linger_ >= 0, "linger", "must be >= 0 seconds");
  const double truth_rate = p.get<double>("truth_rate", 50.0);
  p.check(truth_rate > 0, "truth_rate", "must be positive (Hz)");
  try {
    simulation_ = std::make_unique<sim::Simulation>(std::move(field), params);
  } catch (const std::invalid_argument& e) {
    p.fail(parameter_at_fault(e.what()), e.what());
  }
  truth_every_ = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(params.physics_rate_hz / truth_rate + 0.5));

  for (const char* name : {"front_scan", "back_scan"}) {
    scan_publishers_.push_back(context.publisher<sensor_msgs::msg::LaserScan>(name));
  }
  truth_publisher_ = context.publisher<engrais_msgs::msg::Pose2DStamped>("truth");
  left_status_ = context.publisher<engrais_msgs::msg::WheelStatus>("left_status");
  right_status_ = context.publisher<engrais_msgs::msg::WheelStatus>("right_status");
  context.subscribe<engrais_msgs::msg::WheelCommand>(
      "wheel_command", [this](const std::shared_ptr<const engrais_msgs::msg::WheelCommand>& m) {
        if (!std::isfinite(m->left()) || !std::isfinite(m->right())) {
          context_.logger().warn("ignored a non-finite wheel command");
          return;
        }
        simulation_->set_command({m->left(), m->right()});
        last_command_ = context_.now();
        if (command_timed_out_)
          context_.logger().info("wheel commands again: the wheels follow them");
        command_timed_out_ = false;
      });
  for (const auto& topic : p.get<std::vector<std::string>>("timing_topics", {})) {
    context.subscribe<engrais_msgs::msg::LineSet>(
        topic, [this](const std::shared_ptr<const engrais_msgs::msg::LineSet>& m) {
          const auto points = static_cast<double>(m->input_points());
          if (keep_history_) calls_.emplace_back(points, m->compute_time());
          ++call_count_;
          call_time_sum_ += m->compute_time();
          call_points_sum_ += points;
          call_times_.add(m->compute_time());
        });
  }
  context.subscribe<engrais_msgs::msg::NavState>(
      "nav_state",
      [this](const std::shared_ptr<const engrais_msgs::msg::NavState>& m) { on_nav_state(*m); });
  context.timer(composition::from_seconds(1.0 / params.physics_rate_hz), [this] { step(); });
}

void SimulatedFieldComponent::start() {
  if (!output_dir_.empty()) {
    std::filesystem::create_directories(output_dir_);
    trajectory_csv_.emplace(std::filesystem::path(output_dir_) / "trajectory.csv");
    trajectory_csv_->add(simulation_->last_trajectory_sample());
  }
  drawn_path_.add(simulation_->last_trajectory_sample());
  wall_start_ = std::chrono::steady_clock::now();
  auto line = context_.logger().info();
  line << "profile " << profile_ << "; true lidar mounts";
  for (std::size_t i = 0; i < simulation_->lidar_count(); ++i) {
    const sim::LidarParams& l = simulation_->lidar(i);
    line << " " << l.frame_id << " (" << l.mount.x << ", " << l.mount.y << ", " << l.mount.yaw
         << ")";
  }
}

void SimulatedFieldComponent::finish_summary(double wall_seconds) {
  summary_ = {};
  summary_.field = simulation_->field().name;
  summary_.label = label_;
  summary_.score = simulation_->score();
  if (lanes_ > 0 && static_cast<std::size_t>(lanes_) < summary_.score.lanes_driven.size()) {
    const auto& driven = summary_.score.lanes_driven;
    summary_.score.success =
        summary_.score.crushed.empty() && summary_.score.obstacle_contacts.empty() &&
        std::all_of(driven.begin(), driven.begin() + lanes_, [](bool d) { return d; });
    summary_.notes["lanes_required"] = std::to_string(lanes_);
  }
  if (!lanes_required_.empty()) {
    const auto& driven = summary_.score.lanes_driven;
    std::string list;
    bool all = true;
    for (const std::size_t lane : lanes_required_) {
      all = all && lane < driven.size() && driven[lane];
      list += (list.empty() ? "" : ",") + std::to_string(lane);
    }
    summary_.score.success =
        summary_.score.crushed.empty() && summary_.score.obstacle_contacts.empty() && all;
    summary_.notes["lanes_required"] = list;
  }
  summary_.sim_time = simulation_->time();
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
  summary_.notes["final_state"] = final_state_;
  summary_.notes["final_reason"] = final_reason_;
}

void SimulatedFieldComponent::stop() {
  finish_summary(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count());
  const sim::Score& score = summary_.score;
  context_.logger().info() << (score.success ? "SUCCESS" : "FAILURE") << ": lanes "
                           << score.lanes_driven_count() << "/" << score.lanes_driven.size()
                           << ", crushed " << score.crushed.size() << ", obstacles touched "
                           << score.obstacle_contacts.size() << ", MSE " << score.mse << " m^2, "
                           << summary_.sim_time << " s simulated in " << summary_.wall_time << " s";
  if (output_dir_.empty()) return;
  const std::filesystem::path dir(output_dir_);
  if (trajectory_csv_) trajectory_csv_->close();
  sim::write_summary_json(dir / "summary.json", summary_);
  // A generated field exists only in memory; its plants beside the run make a failure
  // inspectable and let the same field be driven again with --field FILE.
  sim::write_field_csv(simulation_->field(), dir / "field.csv");
  const std::string title = summary_.field + (label_.empty() ? "" : " - " + label_) + " - " +
                            (score.success ? "success" : "failure");
  sim::write_trajectory_svg(dir / "trajectory.svg", simulation_->field(), drawn_path_.samples(),
                            score.crushed, title);
}

void SimulatedFieldComponent::step() {
  const composition::Time now = context_.now();
  if (command_timeout_ > 0 && last_command_ && !command_timed_out_ &&
      now - *last_command_ > composition::from_seconds(command_timeout_)) {
    command_timed_out_ = true;
    simulation_->set_command({0.0, 0.0});
    context_.logger().warn() << "no wheel command for " << command_timeout_
                             << " s: the wheels stop (as the motor bridges do)";
  }
  simulation_->step();
  ++ticks_;
  if (simulation_->trajectory_fired()) {
    const sim::TrajectorySample& sample = simulation_->last_trajectory_sample();
    if (trajectory_csv_) trajectory_csv_->add(sample);
    drawn_path_.add(sample);
  }
  for (std::size_t i : simulation_->fired()) publish_scan(i, now);
  if (simulation_->wheel_status_fired()) {
    const sim::WheelSpeeds& measured = simulation_->wheel_status();
    left_status_.publish(wheel_status(now, "left", measured.left));
    right_status_.publish(wheel_status(now, "right", measured.right));
  }
  if (ticks_ % truth_every_ == 0) {
    engrais_msgs::msg::Pose2DStamped truth;
    truth.header(components::make_header(now, "field"));
    truth.pose().x(simulation_->pose().x);
    truth.pose().y(simulation_->pose().y);
    truth.pose().theta(simulation_->pose().yaw);
    truth_publisher_.publish(std::move(truth));
  }
}

void SimulatedFieldComponent::publish_scan(std::size_t i, composition::Time now) {
  const sim::LaserScan& s = simulation_->scan(i);
  auto m = std::make_shared<sensor_msgs::msg::LaserScan>();
  m->header(components::make_header(now, s.frame_id));
  m->angle_min(s.angle_min);
  m->angle_max(s.angle_max);
  m->angle_increment(s.angle_increment);
  m->time_increment(s.time_increment);
  m->scan_time(s.scan_time);
  m->range_min(s.range_min);
  m->range_max(s.range_max);
  m->ranges(s.ranges);
  m->intensities(s.intensities);
  scan_publishers_[i].publish(std::move(m));
}

void SimulatedFieldComponent::on_nav_state(const engrais_msgs::msg::NavState& state) {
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
    context_.logger().info() << "navigation reached " << state.state() << " (" << state.reason()
                             << "); ending the run in " << linger_ << " s";
    context_.timer(composition::from_seconds(std::max(linger_, 1e-3)),
                   [this] { context_.shutdown(0); });
  }
}

}  // namespace engrais::drivers

ENGRAIS_REGISTER_COMPONENT(
    engrais::drivers::SimulatedFieldComponent, "engrais::SimulatedField",
    "simulated field: both lidars, both wheels (commands in, wheel status out) "
    "and the ground truth (field, profile, lidars, robot, output_dir)")
