// A graph overlay: a small YAML file that changes some components' parameters of a graph file,
// so that a calibration (engrais-calibrate) can be applied to the robot's and the simulation's
// graphs without editing them:
//   components:
//     selector:                # a component of the graph, by name
//       parameters:            # merged into its parameters: maps key by key, anything else
//         lidars: {front: {y: 0.012, yaw: 0.031}}   # replaced
// Graph files have no include mechanism of their own; engrais-sim --overlay and
// engrais-calibrate --write-graph apply an overlay to a loaded graph.
#pragma once

#include <filesystem>
#include <string>

#include "engrais/composition/graph.hpp"

namespace engrais::experiments {

// Throws composition::GraphError "file:line:col: what" for a malformed overlay or one naming a
// component the graph does not have.
void apply_overlay(composition::GraphSpec& graph, const std::filesystem::path& overlay);
void apply_overlay_text(composition::GraphSpec& graph, const std::string& yaml_text,
                        const std::string& file_label);

}  // namespace engrais::experiments
