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

#define EXPECT_CONTAINS(text, needle) \
  EXPECT_NE(std::string(text).find(needle), std::string::npos) << (text)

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
}

TEST(Describe, EveryDescribedKeyIsOneTheComponentReads) {
  // A key in the schema that the component does not read would be refused by the graph: build
  // each described component with the schema's own defaults written out.
  for (const std::string type :
       {"engrais::FuzzyController", "engrais::LidarFilter", "engrais::ObstacleDetector"}) {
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
