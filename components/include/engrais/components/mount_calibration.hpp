// engrais::MountCalibration: watches both lidars' line sets and the wheels' status while the
// robot drives along a lane (live, or a recording replayed into it), and when the graph stops
// estimates the lidars' mounts (calibration/mount_calibration.hpp) and writes them as a graph
// overlay for the navigation's row selector. engrais-calibrate runs it and reads its result.
#pragma once

#include <optional>
#include <string>

#include "engrais/calibration/mount_calibration.hpp"
#include "engrais/components/lidar_frames.hpp"
#include "engrais/composition/component.hpp"

namespace engrais::components {

// The overlay file: the corrected `lidars:` block of the component `component` (the row
// selector), in the form composition/graph_overlay.hpp applies; `source` says where the values
// came from (a comment).
std::string mount_overlay_text(const calibration::CalibrationResult& result,
                               const std::string& component, const std::string& source);

class MountCalibrationComponent final : public composition::Component {
 public:
  explicit MountCalibrationComponent(composition::Context& context);
  void stop() override;

  // Complete once stop() has run.
  const calibration::CalibrationResult& result() const { return result_; }
  const calibration::MountCalibrator& calibrator() const { return calibrator_; }

 private:
  composition::Context& context_;
  calibration::MountCalibrator calibrator_;
  calibration::CalibrationResult result_;
  std::optional<LidarFrames> frames_;  // the selector's: each line set at its frame's mount
  std::string overlay_;                // file to write on success; empty: none
  std::string overlay_component_;      // the selector's name in the navigation graph
};

}  // namespace engrais::components
