// The components' parameter schemas: built by the registry as a graph builds them, every bad
// value is reported at its own key with its file and line, unknown keys and keys of another
// findlines algorithm are errors, the fields no graph could set before are set, and --describe's
// text holds the defaults, ranges and units.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <map>
#include <string>
#include <vector>

#include "engrais/composition/parameter_table.hpp"
#include "error_of.hpp"
#include "support/component_rig.hpp"

namespace engrais {
namespace {

using composition::SchemaRegistry;
using composition::test_support::error_of;

std::string error_building(const std::string& type, const std::string& yaml) {
  return error_of([&] {
    testing::ComponentRig rig;
    (void)rig.make(type, "c", yaml);
  });
}

void builds(const std::string& type, const std::string& yaml) {
  testing::ComponentRig rig;
  EXPECT_NO_THROW((void)rig.make(type, "c", yaml)) << type << " " << yaml;
}

// The value each key of `type`'s schema resolves to from `yaml`.
std::map<std::string, std::string> effective(const std::string& type, const std::string& yaml) {
  const composition::Parameters block(YAML::Load(yaml), "test.yaml", "component 'c'");
  std::map<std::string, std::string> out;
  for (const auto& row : SchemaRegistry::global().effective(type, block))
    out[row.key] = row.default_value;
  return out;
}

TEST(FindlinesParameters, ABadValueIsReportedAtItsOwnKeyAndLine) {
  EXPECT_CONTAINS(error_building("engrais::Findlines", "{tuning: {zeta: 0}}"),
                  "test.yaml:1:17: component 'c' > tuning: parameter 'zeta': must be positive");
  EXPECT_CONTAINS(error_building("engrais::Findlines", "{tuning: {rgop: {population_size: 65}}}"),
                  "test.yaml:1:35: component 'c' > tuning > rgop: parameter 'population_size': "
                  "must be in [1, 64] (got 65)");
  EXPECT_CONTAINS(error_building("engrais::Findlines", "{repeat: {budget_fraction: 1.5}}"),
                  "component 'c' > repeat: parameter 'budget_fraction': must be in (0, 1]");
}

TEST(FindlinesParameters, UnknownKeysAreErrors) {
  EXPECT_CONTAINS(error_building("engrais::Findlines", "{tuning: {zetaa: 0.3}}"),
                  "component 'c' > tuning: unknown parameter 'zetaa'");
  EXPECT_CONTAINS(error_building("engrais::Findlines", "{tuning: {rgpo: {keep_best: 3}}}"),
                  "unknown parameter 'rgpo'");
  EXPECT_CONTAINS(error_building("engrais::Findlines", "{tuning: {rgop: {keep_bets: 3}}}"),
                  "component 'c' > tuning > rgop: unknown parameter 'keep_bets'");
}

TEST(FindlinesParameters, AKeyTheChosenAlgorithmDoesNotUseIsAnError) {
  // Pearl refills by divide_factor, not to a population.
  EXPECT_CONTAINS(
      error_building("engrais::Findlines",
                     "{algorithm: pearl, tuning: {pearl: {population_size: 30}}}"),
      "> tuning > pearl: parameter 'population_size': algorithm 'pearl' does not use it");
  // rgoppni shares points between lines: no labelling runs.
  EXPECT_CONTAINS(error_building("engrais::Findlines",
                                 "{algorithm: rgoppni, tuning: {rgoppni: {alpha_max_cycles: 2}}}"),
                  "algorithm 'rgoppni' does not use it");
  // A key only some algorithms use has no place among the common keys.
  EXPECT_CONTAINS(
      error_building("engrais::Findlines", "{algorithm: pearl, tuning: {population_size: 30}}"),
      "> tuning: parameter 'population_size': not every algorithm uses it: give it in "
      "the block of the algorithm (ruby-genetic, rgop, rgoppn, rgoppni)");
  // A common key has no place in an algorithm's block.
  EXPECT_CONTAINS(error_building("engrais::Findlines", "{tuning: {rgop: {zeta: 0.3}}}"),
                  "algorithm 'rgop' does not use it");
  // Another algorithm's block is checked too, so a switch of algorithm finds it valid.
  EXPECT_CONTAINS(
      error_building("engrais::Findlines", "{algorithm: rgop, tuning: {pearl: {keep_best: 3}}}"),
      "algorithm 'pearl' does not use it");
  builds("engrais::Findlines",
         "{algorithm: rgop, tuning: {outlier_distance: 0.25, rgop: {population_size: 30}, "
         "pearl: {stall_iterations: 2}}}");
}

TEST(FindlinesParameters, EveryFieldIsSettable) {
  const auto v = effective("engrais::Findlines",
                           "{algorithm: pearl, tuning: {neighbourhood_scan_order: 3, "
                           "l1_refit_passes: 0, pearl: {stall_iterations: 4, "
                           "raw_labelling: greedy}}, repeat: {max_runs: 7, scan_period: 0.05}}");
  EXPECT_EQ(v.at("tuning.neighbourhood_scan_order"), "3");
  EXPECT_EQ(v.at("tuning.l1_refit_passes"), "0");
  EXPECT_EQ(v.at("tuning.stall_iterations"), "4");
  EXPECT_EQ(v.at("tuning.raw_labelling"), "greedy");
  EXPECT_EQ(v.at("repeat.max_runs"), "7");
  EXPECT_EQ(v.at("repeat.scan_period"), "0.05");
  // The chosen algorithm's block applies, another's does not.
  const auto w = effective("engrais::Findlines",
                           "{algorithm: rgop, tuning: {rgop: {keep_best: 9}, "
                           "ruby-genetic: {keep_best: 2}}}");
  EXPECT_EQ(w.at("tuning.keep_best"), "9");
}

TEST(SelectorParameters, FieldsNoGraphCouldSetAreSettable) {
  const auto v = effective("engrais::RowSelector",
                           "{reindex_fraction: 0.7, selector: {intercept_factor: 1.5, "
                           "min_row_spacing: 0.4, max_row_spacing: 2.0}, mount_check: "
                           "{gate_angle: 0.2, min_support: 6, point_sigma: 0.05}}");
  EXPECT_EQ(v.at("reindex_fraction"), "0.7");
  EXPECT_EQ(v.at("selector.intercept_factor"), "1.5");
  EXPECT_EQ(v.at("selector.min_row_spacing"), "0.4");
  EXPECT_EQ(v.at("selector.max_row_spacing"), "2");
  EXPECT_EQ(v.at("mount_check.gate_angle"), "0.2");
  EXPECT_EQ(v.at("mount_check.min_support"), "6");
  EXPECT_EQ(v.at("mount_check.point_sigma"), "0.05");
}

TEST(SelectorParameters, ChecksAreReportedAtTheirKey) {
  EXPECT_CONTAINS(error_building("engrais::RowSelector", "{selector: {num_lines: 3}}"),
                  "> selector: parameter 'num_lines': must be even and >= 2");
  EXPECT_CONTAINS(error_building("engrais::RowSelector",
                                 "{selector: {min_row_spacing: 1.0, max_row_spacing: 0.9}}"),
                  "> selector: parameter 'max_row_spacing': must exceed min_row_spacing");
  // The selector's own check (no copy of it in the component), at the key it names.
  EXPECT_CONTAINS(
      error_building("engrais::RowSelector", "{selector: {delta_start: 0.2, delta_max: 0.1}}"),
      "> selector: parameter 'delta_start': selector: "
      "delta_start/delta_step/delta_max inconsistent");
  EXPECT_CONTAINS(error_building("engrais::RowSelector", "{mount_check: {time_constant: 5}}"),
                  "use distance_constant");
}

TEST(FsmParameters, FieldsNoGraphCouldSetAreSettable) {
  const auto v = effective("engrais::RowFsm",
                           "{fsm: {stop_counter_speed: 0.1, stop_linear_speed: 0.02, "
                           "stop_angular_speed: 0.04, heading_gain: 0.7, overrun_factor: 3, "
                           "entry_offset: 0.05, row_direction: {min_points: 20}, "
                           "path: {row_gap: 1.2}}}");
  EXPECT_EQ(v.at("fsm.stop_counter_speed"), "0.1");
  EXPECT_EQ(v.at("fsm.stop_linear_speed"), "0.02");
  EXPECT_EQ(v.at("fsm.stop_angular_speed"), "0.04");
  EXPECT_EQ(v.at("fsm.heading_gain"), "0.7");
  EXPECT_EQ(v.at("fsm.overrun_factor"), "3");
  EXPECT_EQ(v.at("fsm.entry_offset"), "0.05");
  EXPECT_EQ(v.at("fsm.row_direction.min_points"), "20");
  EXPECT_EQ(v.at("fsm.path.row_gap"), "1.2");
  EXPECT_EQ(effective("engrais::RowFsm", "{clearance: {reach_inside: 0.02}}")
                .at("clearance.reach_inside"),
            "0.02");
}

TEST(FsmParameters, ChecksAreReportedAtTheirKey) {
  EXPECT_CONTAINS(error_building("engrais::RowFsm", "{fsm: {stop_sigma: 0.03}}"),
                  "test.yaml:1:20: component 'c' > fsm: parameter 'stop_sigma': must exceed "
                  "slow_sigma");
  EXPECT_CONTAINS(error_building("engrais::RowFsm", "{fsm: {stop_timeout: 0.1}}"),
                  "> fsm: parameter 'stop_timeout': must be at least stop_dwell");
  EXPECT_CONTAINS(error_building("engrais::RowFsm", "{operator_resume_after: 0.2}"),
                  "parameter 'operator_resume_after': must be 0");
  EXPECT_CONTAINS(error_building("engrais::RowFsm", "{initial_mode: auto}"),
                  "parameter 'initial_mode': must be one of manual, automatic, got 'auto'");
}

TEST(ObstacleDetectorParameters, TheCorridorsOwnChecksAreReportedAtTheKeyTheyName) {
  EXPECT_CONTAINS(
      error_building("engrais::ObstacleDetector",
                     "{corridor: {half_width: 0.3, wheel_outer: 0.35}}"),
      "> corridor: parameter 'wheel_outer': corridor: wheel_outer must be within 0..half_width");
  EXPECT_CONTAINS(error_building("engrais::ObstacleDetector", "{lidars: {front: {x: .nan}}}"),
                  "> lidars > front: parameter 'x': must be finite");
}

TEST(LidarFilterParameters, AnInvertedIntervalIsReportedAtItsUpperBound) {
  EXPECT_CONTAINS(error_building("engrais::LidarFilter", "{box: {x_min: 1, x_max: 0}}"),
                  "test.yaml:1:25: component 'c' > box: parameter 'x_max': must be >= x_min");
  EXPECT_CONTAINS(error_building("engrais::LidarFilter", "{combination: both}"),
                  "parameter 'combination': must be one of intersection, union, got 'both'");
  builds("engrais::LidarFilter", "{box: {x_min: -.inf, x_max: 2}, annulus: {r_min: 0.15}}");
}

TEST(MotorBridgeParameters, EachWheelLinkFieldIsReportedAtItsOwnKey) {
  // Once every WheelLink mistake was reported at max_speed.
  EXPECT_CONTAINS(error_building("engrais::MotorBridge",
                                 "{wheel: left, forward_is_clockwise: true, send_period: 0.02, "
                                 "response_timeout: 0.03}"),
                  "parameter 'response_timeout': response_timeout must be shorter than "
                  "send_period");
  EXPECT_CONTAINS(error_building("engrais::MotorBridge",
                                 "{wheel: left, forward_is_clockwise: true, lost_after: 0}"),
                  "parameter 'lost_after': must be >= 1 (got 0)");
  EXPECT_CONTAINS(error_building("engrais::MotorBridge", "{wheel: left}"),
                  "missing required parameter 'forward_is_clockwise'");
  EXPECT_CONTAINS(
      error_building("engrais::MotorBridge", "{wheel: middle, forward_is_clockwise: true}"),
      "parameter 'wheel': must be one of left, right, got 'middle'");
  const auto v = effective("engrais::MotorBridge",
                           "{wheel: right, forward_is_clockwise: false, lost_after: 9}");
  EXPECT_EQ(v.at("lost_after"), "9");
  EXPECT_EQ(v.at("frame_id"), "WHEEL_wheel (left_wheel, right_wheel)");
}

TEST(SimulatedFieldParameters, ABadValueIsReportedAtItsOwnKeyAndLine) {
  EXPECT_CONTAINS(error_building("engrais::SimulatedField", "{field: engrais1, robot: {track: 0}}"),
                  "test.yaml:1:34: component 'c' > robot: parameter 'track': must be positive");
  EXPECT_CONTAINS(error_building("engrais::SimulatedField",
                                 "{field: engrais1, lidars: {back: {range_min: 2, range_max: 1}}}"),
                  "component 'c' > lidars > back: parameter 'range_max': must exceed range_min");
  EXPECT_CONTAINS(error_building("engrais::SimulatedField",
                                 "{field: engrais1, lidars: {front: {dropout_probability: 2}}}"),
                  "parameter 'dropout_probability': must be in [0, 1] (got 2)");
  EXPECT_CONTAINS(error_building("engrais::SimulatedField", "{field: engrais1, physics_rate: 100}"),
                  "parameter 'physics_rate': must be >= 200 (got 100)");
  EXPECT_CONTAINS(error_building("engrais::SimulatedField", "{field: engrais1, profile: rough}"),
                  "parameter 'profile': unknown simulation profile 'rough'");
  EXPECT_CONTAINS(error_building("engrais::SimulatedField", "{profile: perfect}"),
                  "missing required parameter 'field'");
  EXPECT_CONTAINS(error_building("engrais::SimulatedField", "{field: engrais1, robot: {trak: 1}}"),
                  "component 'c' > robot: unknown parameter 'trak'");
}

TEST(SimulatedFieldParameters, EveryFieldIsSettableAndOverridesTheProfile) {
  const auto v =
      effective("engrais::SimulatedField",
                "{field: f, profile: perfect, seed: 9, fields_dir: /tmp, physics_rate: 400, "
                "wheel_status_rate: 8, command_timeout: 0.5, truth_rate: 25, start: {yaw: 0.3}, "
                "robot: {slip_mean: 0.05, max_wheel_accel: 3, odometry_resolution: 0.01}, "
                "mount_error: {yaw: 0.02}, lidars: {back: {beams: 180, dropout_probability: 0.1, "
                "frame_id: rear}}}");
  EXPECT_EQ(v.at("seed"), "9");
  EXPECT_EQ(v.at("fields_dir"), "'/tmp'");
  EXPECT_EQ(v.at("physics_rate"), "400");
  EXPECT_EQ(v.at("wheel_status_rate"), "8");
  EXPECT_EQ(v.at("command_timeout"), "0.5");
  EXPECT_EQ(v.at("truth_rate"), "25");
  EXPECT_EQ(v.at("start.yaw"), "0.3");
  EXPECT_EQ(v.at("robot.slip_mean"), "0.05");
  EXPECT_EQ(v.at("robot.slip_sigma"), "0");  // the perfect profile's
  EXPECT_EQ(v.at("robot.max_wheel_accel"), "3");
  EXPECT_EQ(v.at("robot.odometry_resolution"), "0.01");
  EXPECT_EQ(v.at("mount_error.yaw"), "0.02");
  EXPECT_EQ(v.at("lidars.back.beams"), "180");
  EXPECT_EQ(v.at("lidars.back.dropout_probability"), "0.1");
  EXPECT_EQ(v.at("lidars.back.frame_id"), "'rear'");
  EXPECT_EQ(v.at("lidars.front.noise_sigma"), "0.01");  // the perfect profile's
  // Without a profile, the realistic one's values are the defaults.
  const auto w = effective("engrais::SimulatedField", "{field: f}");
  EXPECT_EQ(w.at("profile"), "realistic");
  EXPECT_EQ(w.at("lidars.front.noise_sigma"), "0.02");
  EXPECT_EQ(w.at("robot.slip_mean"), "0.03");
  EXPECT_EQ(w.at("seed"), "the graph's seed");
  EXPECT_EQ(w.at("lidars.back.x"), "-0.5");
}

TEST(SimRefereeParameters, ChecksAreReportedAtTheirKeyAndEveryFieldIsSettable) {
  EXPECT_CONTAINS(error_building("engrais::SimReferee", "{lanes_required: [0, 1.5]}"),
                  "parameter 'lanes_required': must hold whole lane indices of the field");
  EXPECT_CONTAINS(error_building("engrais::SimReferee", "{lanes: -1}"),
                  "parameter 'lanes': must be >= 0 (got -1)");
  EXPECT_CONTAINS(error_building("engrais::SimReferee", "{linger: -1}"),
                  "parameter 'linger': must be >= 0 (got -1)");
  const auto v = effective("engrais::SimReferee",
                           "{lanes_required: [2, 0], end_states: [End], keep_history: false, "
                           "timing_topics: [/a], linger: 2, label: x}");
  EXPECT_EQ(v.at("lanes_required"), "[2, 0]");
  EXPECT_EQ(v.at("end_states"), "[End]");
  EXPECT_EQ(v.at("keep_history"), "false");
  EXPECT_EQ(v.at("timing_topics"), "[/a]");
  EXPECT_EQ(v.at("linger"), "2");
  EXPECT_EQ(v.at("label"), "'x'");
  EXPECT_EQ(effective("engrais::SimReferee", "{}").at("end_states"), "[End, Lost]");
}

TEST(TeleopParameters, ChecksAreReportedAtTheirKey) {
  EXPECT_CONTAINS(error_building("engrais::Ps4Teleop", "{axis_dpad_x: 64}"),
                  "test.yaml:1:15: component 'c': parameter 'axis_dpad_x': must be in [0, 63] "
                  "(got 64)");
  EXPECT_CONTAINS(error_building("engrais::Ps4Teleop", "{deadzone: 1}"),
                  "parameter 'deadzone': must be in [0, 1) (got 1)");
  EXPECT_CONTAINS(error_building("engrais::KeyboardTeleop", "{hold: 6}"),
                  "parameter 'hold': must be positive and at most 5 seconds (got 6)");
  EXPECT_CONTAINS(error_building("engrais::KeyboardTeleop", "{initial_mode: auto}"),
                  "parameter 'initial_mode': must be one of manual, automatic, got 'auto'");
  EXPECT_CONTAINS(error_building("engrais::TeleopMixer", "{track: 0}"),
                  "parameter 'track': must be positive (got 0)");
  EXPECT_CONTAINS(error_building("engrais::Ps4Teleop", "{heartbeat_period: 0.3}"),
                  "parameter 'heartbeat_period': must be positive and at most 0.25 seconds");
  const auto v = effective("engrais::Ps4Teleop",
                           "{button_release: 10, dpad_fraction: 0.25, sender: pad, heartbeat: "
                           "false, initial_mode: automatic}");
  EXPECT_EQ(v.at("button_release"), "10");
  EXPECT_EQ(v.at("dpad_fraction"), "0.25");
  EXPECT_EQ(v.at("sender"), "'pad'");
  EXPECT_EQ(v.at("heartbeat"), "false");
  EXPECT_EQ(v.at("initial_mode"), "automatic");
  EXPECT_EQ(effective("engrais::KeyboardTeleop", "{hold: 0.8}").at("hold"), "0.8");
}

TEST(OtherParameters, ChecksAreReportedAtTheirKeyAndEveryFieldIsSettable) {
  EXPECT_CONTAINS(error_building("engrais::FoxgloveBridge", "{port: 70000}"),
                  "parameter 'port': must be in [0, 65535] (got 70000)");
  EXPECT_CONTAINS(error_building("engrais::StatusMonitor", "{output: file}"),
                  "parameter 'output': must be one of stdout, log, got 'file'");
  EXPECT_CONTAINS(error_building("engrais::StatusMonitor", "{period: 3600}"),
                  "parameter 'period': must be in (0, 3600) (got 3600)");
  EXPECT_CONTAINS(error_building("engrais::DemoChecker", "{expected: 0}"),
                  "parameter 'expected': must be >= 1 (got 0)");
  EXPECT_CONTAINS(error_building("engrais::ScriptedDrive", "{rate: 0}"),
                  "parameter 'rate': must be positive (got 0)");
  EXPECT_CONTAINS(error_building("engrais::DemoCounter", "{cuont: 3}"),
                  "unknown parameter 'cuont'");
  const auto v = effective("engrais::FoxgloveBridge",
                           "{name: field-pc, max_client_frame: 4096, topics: [/a, /b], "
                           "robot: {wheel_width: 0.15}}");
  EXPECT_EQ(v.at("name"), "'field-pc'");
  EXPECT_EQ(v.at("max_client_frame"), "4096");
  EXPECT_EQ(v.at("topics"), "[/a, /b]");
  EXPECT_EQ(v.at("robot.wheel_width"), "0.15");
  EXPECT_EQ(effective("engrais::StatusMonitor", "{output: log}").at("output"), "log");
}

TEST(Describe, EveryRegisteredComponentTypeIsDescribed) {
  for (const auto& [type, summary] : composition::Registry::global().list())
    EXPECT_TRUE(SchemaRegistry::global().contains(type)) << type << " has no parameter table";
}

TEST(Describe, ShowsDefaultsRangesAndUnits) {
  const auto text = [](const std::string& type) {
    return composition::render_text(SchemaRegistry::global().describe(type));
  };
  EXPECT_CONTAINS(text("engrais::RowFsm"), "fsm.stop_linear_speed");
  EXPECT_CONTAINS(text("engrais::RowFsm"), "number = 0.03 m/s, >= 0");
  EXPECT_CONTAINS(text("engrais::RowFsm"), "rule: fsm.stop_sigma: must exceed slow_sigma");
  EXPECT_CONTAINS(text("engrais::Findlines"), "tuning.ALGORITHM.population_size");
  EXPECT_CONTAINS(text("engrais::Findlines"), "count = 40, [1, 64]");
  EXPECT_CONTAINS(text("engrais::RowSelector"), "selector.max_row_spacing");
  EXPECT_CONTAINS(text("engrais::RowSelector"), "number = 1.75 m, > 0");
  EXPECT_CONTAINS(text("engrais::MotorBridge"), "seconds = 0.02 s, (0, 0.1]");
  EXPECT_CONTAINS(text("engrais::FuzzyController"), "number = 0.22 m/s, > 0");
  EXPECT_CONTAINS(text("engrais::LidarFilter"), "box.x_min");
  EXPECT_CONTAINS(text("engrais::ObstacleDetector"), "corridor.half_width");
  EXPECT_CONTAINS(text("engrais::SimulatedField"), "lidars.front.noise_sigma");
  EXPECT_CONTAINS(text("engrais::SimulatedField"), "number = 0.02 m, >= 0");
  EXPECT_CONTAINS(text("engrais::SimulatedField"), "rule: lidars.back.range_max: must exceed");
  EXPECT_CONTAINS(text("engrais::Ps4Teleop"), "integer = 1, [0, 63]");
}

TEST(Describe, EveryDescribedKeyIsOneTheComponentReads) {
  // A key in the schema that the component does not read would be refused by the graph: build
  // each described component with the schema's own defaults written out.
  for (const std::string type :
       {"engrais::FuzzyController", "engrais::LidarFilter", "engrais::ObstacleDetector",
        "engrais::DemoChecker", "engrais::DemoCounter", "engrais::FoxgloveBridge",
        "engrais::KeyboardTeleop", "engrais::Ps4Teleop", "engrais::ScriptedDrive",
        "engrais::SimReferee", "engrais::StatusMonitor", "engrais::TeleopMixer"}) {
    YAML::Node block(YAML::NodeType::Map);
    for (const auto& row : SchemaRegistry::global().describe(type).rows) {
      if (row.type == "block" || row.type == "string" || row.key.find('.') != std::string::npos)
        continue;
      block[row.key] = YAML::Load(row.default_value);
    }
    builds(type, YAML::Dump(block));
  }
}

}  // namespace
}  // namespace engrais
