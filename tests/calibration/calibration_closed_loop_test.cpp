// Closed loop: the simulated lidars are mounted where the navigation's graph does not say, the
// calibration watches a drive of one field, and the navigation, given the result as an overlay,
// drives another field as well as with true mounts.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>

#include "engrais/components/mount_calibration.hpp"
#include "engrais/experiments/graph_overlay.hpp"
#include "engrais/experiments/sim_run.hpp"

namespace engrais::tests {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The case for the front lidar (2 cm left, turned by 2 deg) and a back lidar off too.
struct TrueMounts {
  double front_y = 0.02, front_yaw = 2.0 * kDeg;
  double back_y = -0.01, back_yaw = std::numbers::pi - 1.5 * kDeg;
};

void mount_lidars(composition::GraphSpec& g, const TrueMounts& m) {
  for (auto& c : g.components) {
    if (c.type != "engrais::SimulatedField") continue;
    c.parameters["lidars"]["front"]["y"] = m.front_y;
    c.parameters["lidars"]["front"]["yaw"] = m.front_yaw;
    c.parameters["lidars"]["back"]["y"] = m.back_y;
    c.parameters["lidars"]["back"]["yaw"] = m.back_yaw;
  }
}

experiments::SimRunRequest request(const std::string& field, int lanes) {
  experiments::SimRunRequest r;
  r.graph = std::filesystem::path(ENGRAIS_LAUNCH_CFG_DIR) / "sim.yaml";
  r.field = field;
  r.seed = 2;
  r.lanes = lanes;
  return r;
}

TEST(CalibrationClosedLoop, CalibratedOnOneFieldDrivesAnother) {
  const TrueMounts truth;
  // 1. Two lanes of engrais1 with the calibration watching (engrais-calibrate --live).
  auto calibrate = request("engrais1", 2);
  calibration::CalibrationResult result;
  calibrate.extend_graph = [&](composition::GraphSpec& g) {
    mount_lidars(g, truth);
    composition::ComponentSpec c;
    c.name = "mount_calibration";
    c.type = "engrais::MountCalibration";
    c.parameters = YAML::Node(YAML::NodeType::Map);
    // The mean lateral offset is not observable from rows: here it was "measured".
    c.parameters["anchor_offset"] = 0.5 * (truth.front_y + truth.back_y);
    c.remaps = {{"front_lines", "/front/lines"},
                {"back_lines", "/back/lines"},
                {"left_status", "/wheels/left/status"},
                {"right_status", "/wheels/right/status"}};
    g.components.push_back(c);
  };
  calibrate.after_run = [&](composition::Host& host) {
    const auto* c = dynamic_cast<const components::MountCalibrationComponent*>(
        host.find_component("mount_calibration"));
    ASSERT_NE(c, nullptr);
    result = c->result();
  };
  const auto watched = experiments::run_simulation(calibrate);
  EXPECT_TRUE(watched.summary.score.success);
  ASSERT_TRUE(result.ok) << result.reason;
  EXPECT_NEAR(result.front_mount.yaw, truth.front_yaw, 0.3 * kDeg);
  EXPECT_NEAR(result.back_mount.yaw, truth.back_yaw, 0.3 * kDeg);
  EXPECT_NEAR(result.front_mount.y, truth.front_y, 0.005);
  EXPECT_NEAR(result.back_mount.y, truth.back_y, 0.005);

  // 2. engrais2 with the overlay engrais-calibrate would write, against the same drive with
  // the graph's mounts.
  const auto dir = std::filesystem::temp_directory_path() / "engrais_calibration_closed_loop";
  std::filesystem::create_directories(dir);
  const auto overlay = dir / "mounts.yaml";
  std::ofstream(overlay) << components::mount_overlay_text(result, "selector", "the test drive");
  auto calibrated = request("engrais2", 1);
  calibrated.overlays = {overlay};
  calibrated.extend_graph = [&](composition::GraphSpec& g) { mount_lidars(g, truth); };
  const auto after = experiments::run_simulation(calibrated);
  auto uncalibrated = request("engrais2", 1);
  uncalibrated.extend_graph = [&](composition::GraphSpec& g) { mount_lidars(g, truth); };
  const auto before = experiments::run_simulation(uncalibrated);
  std::cout << "calibration: front yaw " << result.front.yaw / kDeg << " deg, lateral "
            << result.front.lateral << " m; back yaw " << result.back.yaw / kDeg << " deg, lateral "
            << result.back.lateral << " m; engrais2 MSE calibrated " << after.summary.score.mse
            << " m^2, uncalibrated " << before.summary.score.mse << " m^2 ("
            << before.summary.score.crushed.size() << " crushed)\n";
  EXPECT_TRUE(after.summary.score.success);
  EXPECT_TRUE(after.summary.score.crushed.empty());
  EXPECT_LT(after.summary.score.mse, 0.5 * before.summary.score.mse)
      << "calibrated " << after.summary.score.mse << " m^2, uncalibrated "
      << before.summary.score.mse << " m^2";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace engrais::tests
