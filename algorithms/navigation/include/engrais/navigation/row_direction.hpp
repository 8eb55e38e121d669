// The rows' direction from the plants alone, before any row line is trusted. Seen from before
// sparse or weedy rows, findlines returns a few lines through three or four plants each, as many
// across the rows as along them. The plants themselves say more: projected across the true
// direction, each row's plants fall into one narrow band (the sowing scatter wide), while
// across any other direction they smear out; weeds smear out across every direction. So the
// direction whose projection is most concentrated (the sum of squared band counts) is the
// rows', a projection profile as crop-row detectors use on camera images. The robot uses it to
// face along the rows before it creeps toward them. The bands count objects, not lidar returns:
// a plant a metre away returns four times as many points as one four metres away.
#pragma once

#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "engrais/geometry/types.hpp"

namespace engrais::navigation {

struct RowDirectionParams {
  // Directions tried, from the robot's heading: a robot put down by a person faces along the
  // rows to within 20 degrees; the margin takes the estimate's own spread.
  double max_angle = 0.45;  // rad
  double step = 0.01;       // rad
  // Width of the bands across the direction: about a row's sowing scatter.
  double band = 0.1;  // m
  // The returns in one cell of this grid count as one object (0: every return counts): about a
  // stem's width, so that two plants rarely share a cell.
  double object_cell = 0.05;  // m
  // At least this many objects, and the best direction's concentration at least min_contrast
  // times the median over the directions tried (weeds alone stay below 1.35, sparse rows among
  // as many weeds reach 1.4 and more): otherwise nothing in view runs in rows.
  std::size_t min_points = 12;
  double min_contrast = 1.4;
};

// The rows' direction in the points' frame (rad, in [-max_angle, max_angle]); nullopt when the
// points show none.
std::optional<double> row_direction(const geometry::PointSet& points,
                                    const RowDirectionParams& p = {});

// One point per occupied cell of a `cell` grid (0: every finite point), at the mean of the
// returns in it: the objects row_direction() counts.
geometry::PointSet one_point_per_object(const geometry::PointSet& points, double cell);

// row_direction() of points already reduced to one per object.
std::optional<double> row_direction_of_objects(const geometry::PointSet& objects,
                                               const RowDirectionParams& p = {});

// The objects that line up with a point along the rows' direction: within half_width of the line
// through it. A row's plant has its row's plants on that line; a weed between the rows only the
// weeds that happen to line up with it, a few at most where the rows hold many.
class RowBands {
 public:
  RowBands(const geometry::PointSet& objects, double angle, double half_width);
  // Objects within half_width of the line through p (p itself counted when it is one of them).
  std::size_t support(const geometry::Point2& p) const;
  // The plants among them: objects closer than plant_gap along the direction count as one, as
  // one stem's returns seen from a few places fall into two or three cells.
  std::size_t plants(const geometry::Point2& p) const;
  static constexpr double plant_gap = 0.08;  // m
  // The largest support of any object: what a row in view has.
  std::size_t peak() const { return peak_; }

 private:
  struct Object {
    double across, along;
  };
  double across(const geometry::Point2& p) const;
  // The objects within half_width of the line through p: [first, second) of objects_.
  std::pair<std::size_t, std::size_t> band_of(const geometry::Point2& p) const;
  double sin_, cos_, half_width_;
  std::vector<Object> objects_;  // sorted by their offset across the direction
  std::size_t peak_ = 0;
};

}  // namespace engrais::navigation
