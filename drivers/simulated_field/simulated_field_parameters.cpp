#include "simulated_field_parameters.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "engrais/components/parameter_schema.hpp"
#include "engrais/drivers/simulation_type_names.hpp"
#include "engrais/sim/profile.hpp"

namespace engrais::drivers {

namespace {

using composition::Parameters;
using composition::ParameterTable;
using composition::Range;

ParameterTable<geometry::Pose2> start_table() {
  using P = geometry::Pose2;
  ParameterTable<P> t;
  t.number("x", &P::x, Range::any(), "m", "along the rows from the field's origin");
  t.number("y", &P::y, Range::any(), "m", "across the rows");
  t.number("yaw", &P::yaw, Range::any(), "rad", "heading (0: along +x)");
  return t;
}

// The checks of sim::DiffDriveRobot's constructor, each at its key.
ParameterTable<sim::RobotParams> robot_table() {
  using R = sim::RobotParams;
  ParameterTable<R> t;
  t.number("wheel_radius", &R::wheel_radius, Range::above(0), "m",
           "a wheel's contact strip is twice as long");
  t.number("wheel_width", &R::wheel_width, Range::above(0), "m", "contact strip width");
  t.number("track", &R::track, Range::above(0), "m", "wheel centre to wheel centre");
  t.number("body_length", &R::body_length, Range::above(0), "m", "the body's length");
  t.number("body_width", &R::body_width, Range::above(0), "m", "the body's width");
  t.number("max_wheel_accel", &R::max_wheel_accel, Range::any(), "m/s^2",
           "per wheel rim (0 or less: no limit)");
  t.number("time_constant", &R::time_constant, Range::at_least(0), "s",
           "first-order wheel response (0: immediate)");
  t.number("max_wheel_speed", &R::max_wheel_speed, Range::above(0), "m/s",
           "commands are clamped to +-this");
  t.number("slip_mean", &R::slip_mean, Range::open(-1, 1), "",
           "longitudinal slip: ground speed = rim speed * (1 - slip), a Gauss-Markov process per "
           "wheel of this mean");
  t.number("slip_sigma", &R::slip_sigma, Range::at_least(0), "",
           "its stationary standard deviation");
  t.number("slip_correlation_time", &R::slip_correlation_time, Range::at_least(0), "s",
           "its correlation time (0: a fresh draw every step)");
  t.number("command_resolution", &R::command_resolution, Range::at_least(0), "m/s",
           "each command is rounded to a multiple of this, the motor's speed unit (0: none)");
  t.number("command_noise_sigma", &R::command_noise_sigma, Range::at_least(0), "m/s",
           "then, unless it is a stop, gets this Gaussian noise, held until the next command");
  t.number("odometry_resolution", &R::odometry_resolution, Range::at_least(0), "m/s",
           "the measured rim speeds are rounded to a multiple of this (0: exact)");
  return t;
}

// The checks of sim::Lidar's constructor, each at its key.
ParameterTable<sim::LidarParams> lidar_table() {
  using L = sim::LidarParams;
  ParameterTable<L> t;
  t.text("frame_id", &L::frame_id, "frame of its scans (the robot section's unless given)");
  t.number(
      "x", [](L& l) -> double& { return l.mount.x; }, Range::any(), "m",
      "true mount in the robot's body frame (the robot section's unless given)");
  t.number(
      "y", [](L& l) -> double& { return l.mount.y; }, Range::any(), "m", "true mount");
  t.number(
      "yaw", [](L& l) -> double& { return l.mount.yaw; }, Range::any(), "rad", "true mount");
  t.number("angle_min", &L::angle_min, Range::any(), "rad", "first beam");
  t.number("angle_max", &L::angle_max, Range::any(), "rad", "last beam");
  t.rule(
      "angle_max", [](const L& l) { return l.angle_max > l.angle_min; }, "must exceed angle_min");
  t.rule(
      "angle_max",
      [](const L& l) { return l.angle_max - l.angle_min <= 2.0 * std::numbers::pi + 1e-9; },
      "must be within 2 pi of angle_min");
  t.integer<int>("beams", &L::beam_count, Range::at_least(2), "beams",
                 "from angle_min to angle_max, both included");
  t.number("range_min", &L::range_min, Range::at_least(0), "m", "nearer returns are dropped");
  t.number("range_max", &L::range_max, Range::above(0), "m",
           "a beam without a stem within this has no return (+inf)");
  t.rule(
      "range_max", [](const L& l) { return l.range_max > l.range_min; }, "must exceed range_min");
  t.number("rate", &L::rate_hz, Range::above(0), "Hz", "scans per second");
  t.number("noise_sigma", &L::noise_sigma, Range::at_least(0), "m",
           "Gaussian range noise on every return (0: none)");
  t.number("dropout_probability", &L::dropout_probability, Range::closed(0, 1), "",
           "chance that a return goes missing (+inf, as the TiM reports a beam without echo)");
  return t;
}

ParameterTable<std::vector<sim::LidarParams>> lidars_table() {
  using V = std::vector<sim::LidarParams>;
  ParameterTable<V> t;
  t.block<sim::LidarParams>(
      "front", [](V& v) -> sim::LidarParams& { return v.at(0); }, lidar_table(), "the front lidar");
  t.block<sim::LidarParams>(
      "back", [](V& v) -> sim::LidarParams& { return v.at(1); }, lidar_table(), "the back lidar");
  return t;
}

ParameterTable<sim::MountError> mount_error_table() {
  using E = sim::MountError;
  ParameterTable<E> t;
  t.number("offset", &E::offset, Range::at_least(0), "m",
           "each lidar's true mount is off its given one by a draw in +-this along x and y");
  t.number("yaw", &E::yaw, Range::at_least(0), "rad", "and in +-this in yaw");
  return t;
}

std::string profile_list() {
  std::string list;
  for (const auto& name : sim::profile_names()) list += (list.empty() ? "" : ", ") + name;
  return list;
}

}  // namespace

SimulatedFieldSettings::SimulatedFieldSettings() {
  sim::apply_profile(profile, simulation);
}

const ParameterTable<SimulatedFieldSettings>& simulated_field_table() {
  static const ParameterTable<SimulatedFieldSettings> t = [] {
    using S = SimulatedFieldSettings;
    ParameterTable<S> t;
    t.text("field", &S::field,
           "engrais1..engrais4, a plant CSV, generated:engraisN[:SEED] (a field drawn with paper "
           "field N's rule) or generated:family[:SEED]");
    t.required();
    // The default is a folder of the data folder, which differs between the sources and an
    // install: the schema names it relative to that folder.
    t.custom(
        "fields_dir",
        [](const Parameters& p, S& s) {
          s.fields_dir = p.get<std::string>("fields_dir", s.fields_dir);
        },
        {"fields_dir", "string", "", "", "", "where the paper fields engrais1..4 are read"},
        [](const S& s) {
          return s.fields_dir.empty() ? "launch_cfg/fields (in the data folder)"
                                      : "'" + s.fields_dir + "'";
        });
    // Read before the robot, lidar and mount error blocks: their values override the profile's.
    t.custom(
        "profile",
        [](const Parameters& p, S& s) {
          s.profile = p.get<std::string>("profile", s.profile);
          try {
            sim::apply_profile(s.profile, s.simulation);
          } catch (const std::invalid_argument& e) {
            p.fail("profile", e.what());
          }
        },
        {"profile", "one of: " + profile_list(), "", "", "",
         "the world's imperfections (slip, command and odometry rounding and noise, range noise, "
         "dropped returns, mount error; sim/README.md); the blocks below override its values"},
        [](const S& s) { return s.profile; });
    t.number(
        "physics_rate", [](S& s) -> double& { return s.simulation.physics_rate_hz; },
        Range::at_least(200), "Hz", "physics steps per second");
    t.number(
        "wheel_status_rate", [](S& s) -> double& { return s.simulation.wheel_status_rate_hz; },
        Range::above(0), "Hz", "the wheels' measured speeds are published this often");
    t.custom(
        "seed",
        [](const Parameters& p, S& s) {
          if (p.has("seed")) s.seed = p.get<std::uint64_t>("seed", 0);
        },
        {"seed", "count", "", "", "",
         "the world's random draws (noise, slip, dropouts, mount errors) start from it"},
        [](const S& s) {
          return s.seed ? std::to_string(*s.seed) : std::string("the graph's seed");
        });
    t.block<geometry::Pose2>(
        "start", [](S& s) -> geometry::Pose2& { return s.simulation.start; }, start_table(),
        "the robot's start pose in the field");
    t.number("command_timeout", &S::command_timeout, Range::at_least(0), "s",
             "the wheels stop when no command came for this long, as the motor bridges do (0: "
             "they keep the last command)");
    t.number("truth_rate", &S::truth_rate, Range::above(0), "Hz",
             "the true pose on the truth port this often (rounded to whole physics steps)");
    t.block<sim::RobotParams>(
        "robot", [](S& s) -> sim::RobotParams& { return s.simulation.robot; }, robot_table(),
        "the simulated robot");
    t.block<sim::MountError>(
        "mount_error", [](S& s) -> sim::MountError& { return s.simulation.mount_error; },
        mount_error_table(), "the lidars' true mounts drawn around the given ones");
    t.block<std::vector<sim::LidarParams>>(
        "lidars", [](S& s) -> std::vector<sim::LidarParams>& { return s.simulation.lidars; },
        lidars_table(), "");
    return t;
  }();
  return t;
}

}  // namespace engrais::drivers

ENGRAIS_REGISTER_PARAMETER_TABLE(engrais::drivers::type_names::kSimulatedField,
                                 engrais::drivers::simulated_field_table)
