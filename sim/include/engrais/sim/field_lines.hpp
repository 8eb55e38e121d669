// Row and lane centre lines of fields whose rows bow or end at different x: curves y(x), piecewise
// linear, the fit that turns a row's crops into one, and the lanes between adjacent rows.
#pragma once

#include <cstddef>
#include <vector>

#include "engrais/geometry/types.hpp"

namespace engrais::sim {

// y as a function of x through `points` (x strictly ascending, at least two), piecewise linear
// and continued past both ends along the end segments, so that a pose in the headland still has a
// side of the line and a distance to it. Rows are assumed to run along +x: a row turning by more
// than 90 degrees is not a function of x and cannot be described.
class XCurve {
 public:
  XCurve() = default;
  // Throws std::invalid_argument when x is not strictly ascending or fewer than two points.
  explicit XCurve(std::vector<geometry::Point2> points);
  static XCurve straight(double y, double x_first, double x_last);

  bool empty() const { return points_.empty(); }
  const std::vector<geometry::Point2>& points() const { return points_; }
  double y_at(double x) const;
  double heading_at(double x) const;  // rad, of the segment (or continuation) at x
  // Euclidean distance from (x, y) to the curve, continuations included.
  double distance_to(double x, double y) const;

 private:
  std::size_t segment_at(double x) const;  // index i of the segment points_[i]..points_[i + 1]
  double segment_distance(std::size_t i, double x, double y) const;

  std::vector<geometry::Point2> points_;
};

// A lane: its centre line and its x extent, from the first to the last crop of either of the two
// rows that bound it (so that a row ending early, or a hole at a row's end, shortens nothing but
// that row's own lane sides).
struct LaneLine {
  XCurve centre;
  double x_start = 0.0;
  double x_end = 0.0;
};

// A row's crops (any order) as a smooth centre line: local quadratic regression with tricube
// weights over a window of at least `min_half_window` m each side and at least eight crops,
// sampled every `step` m from the first crop's x to the last's. The jitter of single crops is
// averaged out while a bow of 100 m radius is followed to a millimetre. Throws
// std::invalid_argument for an empty list.
XCurve fit_row_curve(std::vector<geometry::Point2> crops, double step = 0.25,
                     double min_half_window = 3.0);

// x extent of a row's crops.
struct RowExtent {
  double x_first = 0.0;
  double x_last = 0.0;
};

// Lane k between rows k and k + 1 (rows ordered by increasing y): its centre is the vertical
// midpoint of the two rows' curves, sampled every `step` m over the lane's extent.
std::vector<LaneLine> lanes_between(const std::vector<XCurve>& rows,
                                    const std::vector<RowExtent>& extents, double step = 0.25);

// Distance between two adjacent rows at x, measured across the rows (the vertical gap times the
// cosine of the heading between them).
double row_gap_at(const XCurve& lower, const XCurve& upper, double x);

}  // namespace engrais::sim
