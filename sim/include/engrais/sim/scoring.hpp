// Ground truth from the true pose only: crushed crops, lanes driven end to end, in-lane MSE.
// Lanes are the layout's: straight at lane_y(k) over the field's crop extent, or, when the layout
// carries lane lines (curved or ragged rows), between the rows' lines over each lane's own extent,
// with the MSE taken as the squared distance to the lane's centre line.
#pragma once

#include <cstddef>
#include <vector>

#include "engrais/geometry/types.hpp"
#include "engrais/sim/field.hpp"
#include "engrais/sim/plant_index.hpp"
#include "engrais/sim/robot.hpp"

namespace engrais::sim {

struct CrushedCrop {
  std::size_t plant_index = 0;  // into Field::plants
  double x = 0.0;
  double y = 0.0;
  double t = 0.0;  // simulated time of the first contact
};

// The robot touched an obstacle (obstacles.hpp): a failure, recorded once per obstacle.
struct ObstacleContact {
  std::size_t obstacle = 0;  // into Field::obstacles
  double t = 0.0;            // simulated time of the first contact
  double x = 0.0;            // the robot's true pose then
  double y = 0.0;
};

struct ScoringParams {
  double lane_end_margin = 0.5;  // a lane counts from <= its first crop x + this to >= last - this
  double mse_end_margin = 1.0;   // MSE samples need its first crop x + this <= x <= last - this
  double crush_sample_step = 0.005;  // m: max motion of any wheel point between crush checks
};

struct Score {
  std::vector<CrushedCrop> crushed;
  std::vector<bool> lanes_driven;  // one per lane
  double mse = 0.0;                // NaN when no sample fell in a lane inside the MSE window
  std::size_t mse_samples = 0;
  std::vector<ObstacleContact> obstacle_contacts;
  bool success = false;  // every lane driven, no crop crushed, no obstacle touched

  std::size_t lanes_driven_count() const;
};

// Feed it every true pose, in time order (the physics rate is dense enough: between two updates
// the motion is subdivided for the crush test so no crop is skipped).
// Whether a stem of `radius` at (x, y) comes within `clearance` of either wheel's contact strip
// (2 wheel_radius long, wheel_width wide, track apart) at `pose`: what the scorer counts as a
// crushed crop (clearance 0), and what a start pose must stay clear of.
bool wheel_reaches(const RobotParams& robot, const geometry::Pose2& pose, double x, double y,
                   double radius, double clearance = 0.0);

class Scorer {
 public:
  Scorer(const Field& field, const PlantIndex& index, const RobotParams& robot = {},
         ScoringParams params = {});

  void update(double t, const geometry::Pose2& true_pose);
  Score score() const;

  const std::vector<CrushedCrop>& crushed() const { return crushed_; }

 private:
  void check_crush(double t, const geometry::Pose2& pose);
  void track_lanes(const geometry::Pose2& pose);

  FieldLayout layout_;
  const PlantIndex* index_;
  RobotParams robot_;
  ScoringParams params_;
  double reach_ = 0.0;  // farthest wheel-strip point from the body centre

  bool started_ = false;
  double last_t_ = 0.0;
  geometry::Pose2 last_pose_;
  std::vector<bool> is_crushed_;
  std::vector<CrushedCrop> crushed_;
  std::vector<std::size_t> candidates_;

  int stint_lane_ = -1;
  double stint_min_x_ = 0.0, stint_max_x_ = 0.0;
  std::vector<bool> lanes_driven_;
  double sq_sum_ = 0.0;
  std::size_t sq_count_ = 0;
};

}  // namespace engrais::sim
