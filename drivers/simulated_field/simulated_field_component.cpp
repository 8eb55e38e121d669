#include "engrais/drivers/simulated_field.hpp"

#include <algorithm>
#include <cmath>

#include "engrais/components/conversions.hpp"
#include "engrais/composition/data_path.hpp"
#include "engrais/drivers/simulation_type_names.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/msgs/sensor_msgs.hpp"
#include "engrais/sim/profile.hpp"
#include "engrais/sim/run_record.hpp"
#include "engrais/sim/shared_field.hpp"
#include "simulated_field_parameters.hpp"

namespace engrais::drivers {

using composition::Context;
using composition::Parameters;

namespace {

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
        std::pair{"wheel_status_rate", "wheel_status_rate"}}) {
    if (message.find(field) != std::string::npos) return parameter;
  }
  return "physics_rate";
}

}  // namespace

SimulatedFieldComponent::SimulatedFieldComponent(Context& context) : context_(context) {
  const Parameters& p = context.parameters();
  const SimulatedFieldSettings settings = simulated_field_table().read(p);
  const std::string& field_name = settings.field;
  const std::string fields_dir = settings.fields_dir.empty()
                                     ? composition::data_path("launch_cfg/fields").string()
                                     : settings.fields_dir;
  // Shared with the referee of this process, which judges the same plants.
  std::shared_ptr<const sim::Field> field;
  try {
    field = sim::load_shared_field(field_name, fields_dir);
  } catch (const std::exception& e) {
    p.fail("field", e.what());
  }
  sim::SimulationParams params = settings.simulation;
  params.seed = settings.seed.value_or(context.seed());
  const std::string& profile = settings.profile;
  command_timeout_ = settings.command_timeout;
  const double truth_rate = settings.truth_rate;
  try {
    simulation_ = std::make_unique<sim::Simulation>(std::move(field), params);
  } catch (const std::invalid_argument& e) {
    p.fail(parameter_at_fault(e.what()), e.what());
  }
  truth_every_ = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(params.physics_rate_hz / truth_rate + 0.5));
  world_.field(field_name);
  world_.fields_dir(fields_dir);
  world_.profile(profile);
  world_.wheel_radius(params.robot.wheel_radius);
  world_.wheel_width(params.robot.wheel_width);
  world_.track(params.robot.track);
  world_.body_length(params.robot.body_length);
  world_.body_width(params.robot.body_width);
  if (const auto record = context.service<sim::RunRecord>()) {
    record->field_name = simulation_->field().name;
    record->lane_count = simulation_->field().layout.lane_count();
  }

  for (const char* name : {"front_scan", "back_scan"}) {
    scan_publishers_.push_back(context.publisher<sensor_msgs::msg::LaserScan>(name));
  }
  truth_publisher_ = context.publisher<engrais_msgs::msg::Pose2DStamped>("truth");
  true_pose_publisher_ = context.publisher<engrais_msgs::msg::TruePose>("true_pose");
  world_publisher_ = context.publisher<engrais_msgs::msg::SimWorld>("world");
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
  context.timer(composition::from_seconds(1.0 / params.physics_rate_hz), [this] { step(); });
}

void SimulatedFieldComponent::start() {
  // The world first, then the start pose: the referee needs the one to judge the other.
  world_.header(components::make_header(context_.now(), "field"));
  world_publisher_.publish(world_);
  publish_true_pose(context_.now());
  auto line = context_.logger().info();
  line << "profile " << world_.profile() << "; true lidar mounts";
  for (std::size_t i = 0; i < simulation_->lidar_count(); ++i) {
    const sim::LidarParams& l = simulation_->lidar(i);
    line << " " << l.frame_id << " (" << l.mount.x << ", " << l.mount.y << ", " << l.mount.yaw
         << ")";
  }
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
  publish_true_pose(now);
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

// Every physics step's, for the referee: a subsampled pose (the truth port's) would score the run
// differently.
void SimulatedFieldComponent::publish_true_pose(composition::Time now) {
  engrais_msgs::msg::TruePose m;
  m.header(components::make_header(now, "field"));
  m.pose().x(simulation_->pose().x);
  m.pose().y(simulation_->pose().y);
  m.pose().theta(simulation_->pose().yaw);
  m.time(simulation_->time());
  true_pose_publisher_.publish(std::move(m));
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

}  // namespace engrais::drivers

ENGRAIS_REGISTER_COMPONENT(
    engrais::drivers::SimulatedFieldComponent, engrais::drivers::type_names::kSimulatedField,
    "simulated field: both lidars, both wheels (commands in, wheel status out), the ground truth "
    "and, for its referee, the world and every physics step's true pose (field, profile, lidars, "
    "robot)")
