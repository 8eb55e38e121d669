// Scans along the lanes of the four paper fields, with the true rows in each sensor frame.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "engrais/geometry/types.hpp"

namespace engrais::findlines::bench {

struct TrueRow {
  double slope = 0.0;  // sensor frame
  double intercept = 0.0;
  bool visible = false;  // at least a few returns lie on it
};

struct ScanCase {
  std::string field;
  int lidar = 0;  // 0 front, 1 back: each has its own extractor
  geometry::PointSet points;
  std::vector<TrueRow> rows;
};

// Every field in driving order: lanes 0..4, a pose every `step` m with a slowly varying heading
// (+-8 deg) and lateral offset (+-0.12 m), front and back lidars interleaved.
const std::vector<ScanCase>& all_scans();
// Scans of a dense synthetic field (rows 0.6 m apart, a stem every 5 cm) in which nearly every
// beam returns: the ~360-point inputs of the Pearl target, beyond the paper fields.
// Rendered on first use.
const std::vector<ScanCase>& dense_scans();
std::size_t dense_scan_count();
const char* renderer_name();

}  // namespace engrais::findlines::bench
