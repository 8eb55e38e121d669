// engrais::MountCalibration (see mount_calibration.hpp): line sets and wheel status in, the
// estimated mounts out when the graph stops.
#include "engrais/components/mount_calibration.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>

#include "engrais/components/conversions.hpp"
#include "engrais/components/mount_parameters.hpp"
#include "engrais/components/parameter_schema.hpp"
#include "engrais/components/type_names.hpp"
#include "engrais/composition/robot_values.hpp"
#include "engrais/msgs/engrais_msgs.hpp"

namespace engrais::components {

using composition::Context;
using composition::Parameters;

namespace {

double stamp_of(const std_msgs::msg::Header& header) {
  return composition::to_seconds(composition::from_stamp(header.stamp()));
}

using composition::ParameterTable;
using composition::Range;

struct CalibrationSettings {
  calibration::CalibrationParams params;
  std::string overlay;
  std::string overlay_component = "selector";
  // The mounts go into params once read.
  LidarMount front{calibration::CalibrationParams{}.front_nominal, "sick_front_link"};
  LidarMount back{calibration::CalibrationParams{}.back_nominal, "sick_back_link"};
};

const ParameterTable<CalibrationSettings>& table() {
  static const ParameterTable<CalibrationSettings> t = [] {
    using S = CalibrationSettings;
    using C = calibration::CalibrationParams;
    ParameterTable<S> t;
    // The same block as the row selector's: the mounts the navigation believes.
    t.block<S>(
        "lidars", [](S& s) -> S& { return s; }, lidar_pair_table<CalibrationSettings>(),
        "the lidars' mounts the graph gives and their frame ids");
    const auto param = [&t](const char* key, double C::*member, Range range, const char* unit,
                            const char* doc) {
      t.number(
          key, [member](S& s) -> double& { return s.params.*member; }, range, unit, doc);
    };
    const auto count = [&t](const char* key, std::size_t C::*member, const char* unit,
                            const char* doc) {
      t.integer<std::size_t>(
          key, [member](S& s) -> std::size_t& { return s.params.*member; }, Range::any(), unit,
          doc);
    };
    t.number(
        "wheel_separation", [](S& s) -> double& { return s.params.odometry.wheel_separation; },
        Range::above(0), "m", "between the wheels' contact points (odometry)");
    t.number(
        "wheel_status_max_age", [](S& s) -> double& { return s.params.odometry.max_reading_age; },
        Range::above(0), "s", "an older wheel reading is an unknown speed");
    t.choice<calibration::LateralAnchor>(
        "anchor", [](S& s) -> calibration::LateralAnchor& { return s.params.anchor; },
        {{"mean", calibration::LateralAnchor::Mean},
         {"front", calibration::LateralAnchor::Front},
         {"back", calibration::LateralAnchor::Back}},
        "which lateral offset keeps its graph value (plus anchor_offset)");
    param("anchor_offset", &C::anchor_offset, Range::open(-1, 1), "m",
          "the anchored lateral error when it was measured");
    param("max_row_angle", &C::max_row_angle, Range::above(0), "rad",
          "a row runs within this of the robot's heading");
    param("max_row_distance", &C::max_row_distance, Range::above(0), "m",
          "and passes within this of the robot centre");
    count("min_support", &C::min_support, "points", "points behind a line");
    param("track_gate_distance", &C::track_gate_distance, Range::above(0), "m",
          "a row followed from scan to scan moves at most this");
    param("track_gate_angle", &C::track_gate_angle, Range::above(0), "rad",
          "and turns at most this");
    param("track_max_gap", &C::track_max_gap, Range::above(0), "s",
          "a track ends after this long without its row");
    param("min_track_distance", &C::min_track_distance, Range::at_least(0), "m",
          "driven along a track for it to count");
    param("pair_max_dt", &C::pair_max_dt, Range::at_least(0), "s",
          "a row seen by both lidars in scans at most this far apart");
    param("pair_gate_angle", &C::pair_gate_angle, Range::above(0), "rad",
          "first pass: pairs within this angle (the graph's mounts)");
    param("pair_gate_distance", &C::pair_gate_distance, Range::above(0), "m", "and this distance");
    param("pair_gate_angle_fine", &C::pair_gate_angle_fine, Range::above(0), "rad",
          "later passes (the estimate): within this angle");
    param("pair_gate_distance_fine", &C::pair_gate_distance_fine, Range::above(0), "m",
          "and this distance");
    param("max_curvature", &C::max_curvature, Range::above(0), "rad/m",
          "a step turning less than this per metre is along the rows");
    param("min_distance", &C::min_distance, Range::above(0), "m",
          "refused unless driven this far along rows while tracking them");
    count("min_rows", &C::min_rows, "rows", "distinct rows, at least one on each side");
    count("min_pairs", &C::min_pairs, "pairs", "rows seen by both lidars at once");
    param("max_yaw_sigma", &C::max_yaw_sigma, Range::above(0), "rad",
          "refused when a yaw is known worse than this");
    param("max_offset_sigma", &C::max_offset_sigma, Range::above(0), "m",
          "or the lateral offset difference worse than this");
    t.text("overlay", &S::overlay, "write the measured mounts as a graph overlay to this file");
    t.text("overlay_component", &S::overlay_component, "the component the overlay sets");
    t.rule(
        "overlay_component", [](const S& s) { return !s.overlay_component.empty(); },
        "must name a component");
    return t;
  }();
  return t;
}

CalibrationSettings read_settings(const Parameters& p) {
  CalibrationSettings s = table().read(p);
  s.params.front_nominal = s.front.pose;
  s.params.back_nominal = s.back.pose;
  return s;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6f", v);
  return text;
}

}  // namespace

std::string mount_overlay_text(const calibration::CalibrationResult& r,
                               const std::string& component, const std::string& source) {
  constexpr double deg = 180.0 / std::numbers::pi;
  const auto mount = [](const geometry::Pose2& m) {
    return "{x: " + number(m.x) + ", y: " + number(m.y) + ", yaw: " + number(m.yaw) + "}";
  };
  std::string t;
  t += "# Lidar mounts estimated by engrais-calibrate from " + source + ".\n";
  t += "# front: yaw " + number(r.front.yaw * deg) + " deg (sigma " +
       number(r.front.yaw_sigma * deg) + "), lateral " + number(r.front.lateral * 1000.0) +
       " mm; back: yaw " + number(r.back.yaw * deg) + " deg (sigma " +
       number(r.back.yaw_sigma * deg) + "), lateral " + number(r.back.lateral * 1000.0) +
       " mm, against the graph's mounts.\n";
  t += "# The lateral offset common to both lidars is not observable from rows: it is anchored\n";
  t += "# (engrais-calibrate --anchor), see algorithms/calibration/.../mount_calibration.hpp.\n";
  t += "# Apply with engrais-sim --overlay FILE, engrais-calibrate --write-graph, or by copying\n";
  t += "# the lidars block into the component's parameters in the graph file.\n";
  t += "components:\n";
  t += "  " + component + ":\n";
  t += "    parameters:\n";
  t += "      lidars:\n";
  t += "        front: " + mount(r.front_mount) + "\n";
  t += "        back: " + mount(r.back_mount) + "\n";
  return t;
}

MountCalibrationComponent::MountCalibrationComponent(Context& context)
    : context_(context), calibrator_(read_settings(context.parameters()).params) {
  const CalibrationSettings settings = read_settings(context.parameters());
  overlay_ = settings.overlay;
  overlay_component_ = settings.overlay_component;
  frames_.emplace(settings.front.frame_id, settings.back.frame_id, context.logger(),
                  context.clock());
  const auto on_lines = [this](std::size_t port_lidar, const char* port,
                               const engrais_msgs::msg::LineSet& m) {
    const auto lidar = frames_->lidar_of(m.header().frame_id(), port_lidar, port);
    if (!lidar) return;
    calibrator_.add_lines(
        *lidar == LidarFrames::kFront ? calibration::LidarId::Front : calibration::LidarId::Back,
        stamp_of(m.header()), to_lines(m));
  };
  context.subscribe<engrais_msgs::msg::LineSet>(
      "front_lines", [on_lines](const std::shared_ptr<const engrais_msgs::msg::LineSet>& m) {
        on_lines(LidarFrames::kFront, "front_lines", *m);
      });
  context.subscribe<engrais_msgs::msg::LineSet>(
      "back_lines", [on_lines](const std::shared_ptr<const engrais_msgs::msg::LineSet>& m) {
        on_lines(LidarFrames::kBack, "back_lines", *m);
      });
  context.subscribe<engrais_msgs::msg::WheelStatus>(
      "left_status", [this](const std::shared_ptr<const engrais_msgs::msg::WheelStatus>& m) {
        calibrator_.add_wheel(calibration::Wheel::Left, stamp_of(m->header()), m->speed());
      });
  context.subscribe<engrais_msgs::msg::WheelStatus>(
      "right_status", [this](const std::shared_ptr<const engrais_msgs::msg::WheelStatus>& m) {
        calibrator_.add_wheel(calibration::Wheel::Right, stamp_of(m->header()), m->speed());
      });
}

void MountCalibrationComponent::stop() {
  result_ = calibrator_.solve();
  if (!result_.ok) {
    context_.logger().warn("no calibration: " + result_.reason);
    return;
  }
  constexpr double deg = 180.0 / std::numbers::pi;
  context_.logger().info() << "lidar mounts: front yaw " << result_.front.yaw * deg
                           << " deg, lateral " << result_.front.lateral * 1000.0 << " mm; back yaw "
                           << result_.back.yaw * deg << " deg, lateral "
                           << result_.back.lateral * 1000.0 << " mm (from "
                           << result_.along_distance << " m along rows)";
  if (overlay_.empty()) return;
  std::ofstream out(overlay_);
  out << mount_overlay_text(result_, overlay_component_, "a drive of the graph");
  if (!out) context_.logger().error("cannot write the overlay '" + overlay_ + "'");
}

}  // namespace engrais::components

ENGRAIS_REGISTER_COMPONENT(engrais::components::MountCalibrationComponent,
                           engrais::components::type_names::kMountCalibration,
                           "front/back line sets and wheel status -> the lidars' mounts "
                           "(yaw, lateral offset) estimated when the graph stops, as an overlay")
ENGRAIS_REGISTER_PARAMETER_TABLE(engrais::components::type_names::kMountCalibration,
                                 engrais::components::table)
// The lidars' mounts from the graph's robot section, unless this block gives them.
ENGRAIS_REGISTER_ROBOT_VALUES(engrais::components::type_names::kMountCalibration,
                              engrais::composition::lidar_mounts_and_frames({"front", "back"}))
