// Tuning of "pcl-ransac": PCL's RANSAC line model run again and again, each line's inliers taken
// away before the next search (sequential RANSAC), the textbook alternative to the six energy
// methods (docs/design/findlines.md, section 7). The algorithm exists only in builds that found
// PCL (pcl_ransac_available()); this header does not need PCL.
#pragma once

#include <cstddef>

namespace engrais::findlines {

struct PclRansacParams {
  double distance_threshold = 0.05;  // m; a point within this of a line is one of its inliers
  std::size_t max_iterations = 200;  // RANSAC hypotheses per line at most
  // A line needs this many inliers (at least 3, PCL's minimum to refit one); the search ends at
  // the first that has fewer. 8 raw returns are one or two stems; on centre-of-mass points
  // (`clustered`) 4 is the six's min_model_points.
  std::size_t min_inliers = 8;
  std::size_t max_lines = 8;  // the search ends after this many lines
  // Fit the centre-of-mass clusters of the one-point variants (Params::cluster_epsilon) instead
  // of the raw returns.
  bool clustered = false;

  // Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

// Whether this build has PCL and so "pcl-ransac" (algorithm_names() lists it only then).
bool pcl_ransac_available();

}  // namespace engrais::findlines
