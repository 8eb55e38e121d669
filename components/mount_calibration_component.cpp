// engrais::MountCalibration (see mount_calibration.hpp): line sets and wheel status in, the
// estimated mounts out when the graph stops.
#include "engrais/components/mount_calibration.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>

#include "engrais/components/conversions.hpp"
#include "engrais/components/mount_parameters.hpp"

namespace engrais::components {

using composition::Context;
using composition::Parameters;

namespace {

double stamp_of(const std_msgs::msg::Header& header) {
  return composition::to_seconds(composition::from_stamp(header.stamp()));
}

calibration::CalibrationParams read_params(const Parameters& p) {
  calibration::CalibrationParams c;
  // The same block as the row selector's: the mounts the navigation believes.
  const Parameters mounts = p.child("lidars");
  c.front_nominal = read_mount(mounts.child("front"), c.front_nominal);
  c.back_nominal = read_mount(mounts.child("back"), c.back_nominal);
  c.odometry.wheel_separation = p.get<double>("wheel_separation", c.odometry.wheel_separation);
  p.check(c.odometry.wheel_separation > 0, "wheel_separation", "must be positive (m)");
  const std::string anchor = p.get<std::string>("anchor", "mean");
  p.check(anchor == "mean" || anchor == "front" || anchor == "back", "anchor",
          "must be mean, front or back, got '" + anchor + "'");
  c.anchor = anchor == "front"  ? calibration::LateralAnchor::Front
             : anchor == "back" ? calibration::LateralAnchor::Back
                                : calibration::LateralAnchor::Mean;
  c.anchor_offset = p.get<double>("anchor_offset", c.anchor_offset);
  p.check(std::isfinite(c.anchor_offset) && std::abs(c.anchor_offset) < 1.0, "anchor_offset",
          "must be a finite offset in metres (|offset| < 1)");
  c.min_distance = p.get<double>("min_distance", c.min_distance);
  p.check(c.min_distance > 0 && std::isfinite(c.min_distance), "min_distance",
          "must be positive (m)");
  return c;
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
    : context_(context), calibrator_(read_params(context.parameters())) {
  const Parameters& p = context.parameters();
  overlay_ = p.get<std::string>("overlay", "");
  overlay_component_ = p.get<std::string>("overlay_component", "selector");
  p.check(!overlay_component_.empty(), "overlay_component", "must name a component");
  context.subscribe<engrais_msgs::msg::LineSet>(
      "front_lines", [this](const std::shared_ptr<const engrais_msgs::msg::LineSet>& m) {
        calibrator_.add_lines(calibration::LidarId::Front, stamp_of(m->header()), to_lines(*m));
      });
  context.subscribe<engrais_msgs::msg::LineSet>(
      "back_lines", [this](const std::shared_ptr<const engrais_msgs::msg::LineSet>& m) {
        calibrator_.add_lines(calibration::LidarId::Back, stamp_of(m->header()), to_lines(*m));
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
                           "engrais::MountCalibration",
                           "front/back line sets and wheel status -> the lidars' mounts "
                           "(yaw, lateral offset) estimated when the graph stops, as an overlay")
