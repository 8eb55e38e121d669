// The findlines algorithms behind one interface, selectable by name: the six energy methods of
// docs/design/findlines.md (sections 3-6) and, in builds with PCL, sequential RANSAC (section 7).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include "engrais/findlines/params.hpp"
#include "engrais/geometry/types.hpp"

namespace engrais::findlines {

struct Result {
  // Each line: slope, intercept, x extent and support (number of, possibly clustered, points)
  // of its points, energy = sum of their perpendicular distances. Nearest (|offset|) first.
  geometry::LineList lines;
  std::size_t input_points = 0;  // points the algorithm worked on (after clustering if any)
  // Energy of the returned configuration, equation (1) of docs/design/findlines.md (pcl-ransac:
  // its distance and outlier terms; it has no neighbourhood).
  double energy = 0.0;
};

// One object per lidar: the Ruby family remembers the previous call's lines. Not thread-safe.
class LineExtractor {
 public:
  virtual ~LineExtractor() = default;
  virtual std::string_view name() const = 0;
  // Points in the sensor frame, in scan order (clustering relies on it).
  virtual Result extract(std::span<const geometry::Point2> points) = 0;
  // Forgets what earlier calls left behind (models, slope reference); the RNG is not rewound.
  virtual void reset() = 0;
};

// "pearl", "ruby", "ruby-genetic", "rgop", "rgoppn", "rgoppni", and "pcl-ransac" when
// pcl_ransac_available().
std::span<const std::string_view> algorithm_names();

// Validates `params`; throws std::invalid_argument listing the known names for an unknown one
// (and saying so for pcl-ransac in a build without PCL).
// All randomness comes from a std::mt19937_64 seeded with `seed`.
std::unique_ptr<LineExtractor> make_line_extractor(std::string_view name, const Params& params = {},
                                                   std::uint64_t seed = 0);

}  // namespace engrais::findlines
