// Anything in the robot's corridor that is not a stem: one lidar's returns, in beam order and in
// the robot frame, clustered into blobs; a blob wider than a stem, or two leg-sized blobs side by
// side, is an obstacle. Crops and weeds are stems of a few centimetres and never are, and neither
// are a row's plants seen as one blob where they stand close together (CorridorParams).
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "engrais/geometry/types.hpp"

namespace engrais::obstacle {

struct CorridorParams {
  // Across: the wheels' outer edges are 0.35 m from the centre line; 5 cm more for the margin.
  double half_width = 0.40;  // m
  // Along the direction of travel, from the robot's body end (0.55 m from its centre: the body
  // is 1.1 m long) to `range` beyond it.
  double body_end = 0.55;  // m
  double range = 1.5;      // m
  // Consecutive returns closer than this belong to one blob; up to max_missing beams without a
  // return inside a blob are bridged (a dropped return must not split a box in two stems). Given
  // the previous scan, a beam is bridged only where that scan's same beam hit at the blob's
  // range: a dropped echo is an accident of one scan, while the beam that passes between two
  // stems side by side sees past them scan after scan.
  double cluster_gap = 0.10;  // m
  int max_missing = 1;
  int min_points = 3;  // fewer returns are noise, not a thing
  // Two stems one behind the other, a few centimetres apart across the beams, are within
  // cluster_gap of each other and read as one blob a leg's width or more. A blob that parts, at
  // some beam, into two runs of returns each narrower than a leg (leg_min_width) whose median
  // ranges differ by more than depth_step is taken for such stems. With the realistic range
  // noise (2 cm) the medians of two runs of four returns of one surface differ by 1.7 cm (one
  // standard deviation); depth_step is three of those. Width guards the rest: a leg's round face
  // recedes to its edges, but cut anywhere it leaves a run as wide as a leg, and a box wider than
  // two legs always leaves one run wider than a leg.
  double depth_step = 0.05;  // m
  // Widths are measured across the beams, where range noise does not widen them. A stem of the
  // paper fields (4 cm) measures at most its diameter and half a beam's footprint (under 5 cm);
  // two stems 5 cm apart (the closest the simulated weeds stand) read as one blob of up to 9 cm.
  // A 0.12 m leg reads 0.09-0.12 m in 89 % of the blobs it gives, most of the rest being slivers
  // of a leg half hidden by the other (bench/obstacle/corridor_survey).
  double stem_width = 0.09;  // m: wider is an obstacle
  // Two blobs of a leg's width whose centres are at most leg_pair_distance apart, with the beams
  // between them seeing past both (not a stem in front cutting one thing in two), are a person,
  // whatever their width against a stem. The least is above any stem's: the crops of a row end
  // seen side by side must not make a person.
  double leg_min_width = 0.06;     // m
  double leg_max_width = 0.20;     // m
  double leg_pair_distance = 0.5;  // m
  // A blob on a row is the row's plants: another plant stands min_row_gap to row_gap from it
  // along the rows (to within row_angle: sowing scatters them). In engrais2's narrow, scattered
  // rows two or three plants a few centimetres apart read as one blob up to 0.14 m wide, and
  // stand up to 5 cm inside the corridor's margin beyond the wheels. Such a blob, or a leg or a
  // box among the plants, counts (as an object wider than a stem, or as a leg of a pair) only
  // where its inner edge, across the rows, comes within wheel_outer of the robot's centre line:
  // where the wheels would touch it.
  double wheel_outer = 0.35;  // m
  double min_row_gap = 0.2;   // m: closer returns may be the same plant
  double row_gap = 1.0;       // m
  double row_angle = 0.3;     // rad
};

// Throws std::invalid_argument naming the first inconsistent field.
void validate(const CorridorParams& params);

struct Blob {
  double distance = 0.0;  // m from the body end to its nearest return, along the corridor
  double width = 0.0;     // m across the beams
  double lateral = 0.0;   // m, centre offset from the corridor's centre line (robot y, > 0 left)
  std::size_t points = 0;
  std::size_t first_beam = 0, last_beam = 0;  // indices into the scan's points
  double range = 0.0;                         // m from the sensor to its nearest return
  geometry::Point2 centre;                    // mean of its returns, robot frame
  // m, how near its inner edge comes to the robot's centre line: across the robot, its centre's
  // distance less half its width; for a blob on a row, across the rows, the first quartile of its
  // returns' distances.
  double inner = 0.0;
  bool row_plant = false;  // on a row and beyond the wheels: never an obstacle nor a leg
  bool stems = false;      // two stems one behind the other (depth_step): neither object nor leg
};

struct CorridorReport {
  bool blocked = false;
  std::string what;  // "person (two legs)" or "object 0.30 m wide"; empty when clear
  double distance = std::numeric_limits<double>::infinity();
  double width = 0.0;
  double lateral = 0.0;
  std::size_t blobs = 0;  // every blob in the corridor, stems included
};

// `points`: one per beam in beam order, robot frame, NaN where the beam has no return; `sensor`:
// the lidar's position in the robot frame; `direction` +1 checks ahead (x > 0), -1 behind;
// `beam_increment` the angle between beams (rad): a blob's width is its returns' extent plus half
// a beam's footprint; `row_direction` the rows' direction in the robot frame (rad; the lane
// estimate's angle when there is one: the robot drives along the rows).
// `previous`: the same lidar's previous scan, converted alike (empty, or another beam count: no
// previous scan, and every missing return within max_missing is bridged).
CorridorReport check_corridor(const std::vector<geometry::Point2>& points, geometry::Point2 sensor,
                              int direction, const CorridorParams& params,
                              double beam_increment = 0.0, double row_direction = 0.0,
                              const std::vector<geometry::Point2>& previous = {});

// The blobs check_corridor() judged, for tests and tools.
std::vector<Blob> corridor_blobs(const std::vector<geometry::Point2>& points,
                                 geometry::Point2 sensor, int direction,
                                 const CorridorParams& params, double beam_increment = 0.0,
                                 double row_direction = 0.0,
                                 const std::vector<geometry::Point2>& previous = {});

}  // namespace engrais::obstacle
