// Row-model initialisation, selection and prediction: the N row slots around the robot, filled
// by the lines of each period by their intercept steps from the slots (Algorithm 5 of the
// method), predicted from the row spacing where a row is not seen.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "engrais/geometry/types.hpp"
#include "engrais/navigation/odometry.hpp"
#include "engrais/navigation/types.hpp"

namespace engrais::navigation {

struct SelectorParams {
  std::size_t num_lines = 4;      // N, even, >= 2; half on each side of the robot
  std::size_t init_samples = 10;  // windows averaged for the row spacing
  // Initialisation ("find my lane"): the lane the robot stands in is bounded by the nearest
  // row on each side. A pair qualifies when its lines run within init_max_angle of the robot's
  // heading (a person places the robot up to 20 degrees off the rows), are parallel within
  // init_same_angle, lie on either side of the robot and each at least init_wheel_clearance
  // from its centre (a row closer than that would run under a wheel: the wheels' outer edges
  // are 0.35 m out, less the sowing scatter), and are a plausible row spacing apart. Nothing
  // here assumes the robot starts centred or aligned.
  double init_max_angle = 0.45;        // rad
  double init_same_angle = 0.1;        // rad
  double init_wheel_clearance = 0.25;  // m
  // Each line of the pair must also be a row, not a few scattered plants that happen to
  // align: its support must be at least init_min_support times that of the best-supported
  // near-horizontal candidate on the same side of the robot (per side, because a row seen by
  // both lidars has twice the points of one seen by one, and weeds thin some rows of engrais4).
  // Without it the closest pair wins whatever its support, and on
  // engrais2 (rows scattered by +-0.10 m) a 4-6 point line 0.2 m right of the robot beat the
  // 250-point row at 0.5 m in most of the samples: the spacing came out 0.76 m instead of
  // 1.0 m, beyond what refine_spacing's gate can correct, and the robot followed a lane centre
  // 0.12 m off (rgoppni engrais2 seeds 14 and 17). 0 disables.
  double init_min_support = 0.25;
  // A lane has no row inside it. Given the period's points, a pair is refused where the densest
  // band init_interior_band wide between its two lines (leaving out init_interior_band of each
  // line's side) holds both init_interior_ratio times the plants of the weaker of its two rows
  // (each counted within init_interior_band of its line) and init_interior_contrast times what
  // a band holds on average between the lines. Plants are counted as occupied 8 cm cells, since a
  // weed near a lidar returns ten times the echoes of a row plant across the lane. A field's first
  // plants seen from before the rows made such pairs: one row and a line through four weeds
  // beyond the next row, 1.6 m apart on rows 1.07 m apart, and the robot entered along the row
  // between them. Weeds spread across the lane. 0 disables. And that band holds a row only with
  // init_interior_min_plants plants or more (neighbouring cells along it are one stem seen
  // from a few places): two weeds in line halfway between a robot's rows, 1.5 m apart, held a
  // robot that stood in its lane in Initial for the whole run, while a row inside a pair shows
  // a plant every 0.1-0.9 m.
  double init_interior_band = 0.15;  // m
  double init_interior_ratio = 0.3;
  double init_interior_contrast = 3.0;
  std::size_t init_interior_min_plants = 3;
  // Plausible row spacings: a pair farther apart than max_row_spacing is not one lane. Rows of the
  // crops this robot drives between lie 0.9-1.6 m apart; the bound sits above that and below
  // twice the narrowest, so that a lane whose nearer row is not in view yet (ragged row ends,
  // a hole at the start) is not taken for a lane two rows wide: the robot waits or creeps on
  // until that row shows. Set it for fields with wider rows. The lower bound is the robot's
  // own width: 0.70 m over its wheels' outer edges, so rows closer than 0.8 m leave it less
  // than 5 cm a side and are not a lane it can drive. Two lines that close are a row and a
  // line of weeds beside it: on rows 1.11 m apart, with weeds lined up along the lane's middle,
  // a 0.3 m bound took the left row and those weeds for a lane 0.64 m wide, and the robot drove
  // every lane with its left wheel on a row (190 crops), its right row matched one slot out.
  double min_row_spacing = 0.8;   // m
  double max_row_spacing = 1.75;  // m
  double delta_start = 0.05;      // Algorithm 5's expanding tolerance
  double delta_step = 0.05;
  double delta_max = 0.30;
  double intercept_factor = 1.2;  // intercept tolerance = factor * delta (m)
  // Without odometry: cycles without any match during which the last selection is kept, then
  // "lost". With odometry the kept rows move with the robot, so they stay usable for as long as
  // the robot has not driven hold_distance (or turned hold_turn) since the last match: a hole or
  // the headland is crossed on them. The lane estimate's uncertainty, not this, decides when the
  // robot must stop; this only bounds how far rows are extrapolated for matching.
  std::size_t hold_cycles = 4;
  double hold_distance = 8.0;  // m
  double hold_turn = 3.2;      // rad
  // Outlier rejection: every found row implies a lane centre (its offset minus its slot's place
  // in a lane of spacing d) and a field angle. A found line whose lane centre lies farther than
  // consistency_tolerance from the weighted median of all of them, or whose angle is farther
  // than consistency_angle, is a weed line or a row end fitted badly: it is dropped and its slot
  // predicted. Weeds of the paper fields keep >= 0.15 m from the row lines. <= 0 disables.
  double consistency_tolerance = 0.12;  // m
  double consistency_angle = 0.15;      // rad
  // The row spacing keeps being estimated while tracking: each cycle with rows found in two or
  // more slots gives a least-squares spacing (offset_i = c + place_i d), averaged over the run
  // weighted by its information. The initialisation pairs (a few metres of the first rows,
  // extrapolated) count as spacing_prior_weight; a cycle's spacing farther than
  // spacing_gate * d from the estimate is ignored. A spacing wrong by e shifts a lane centre
  // predicted from an outer row by 1.5 e, which the 0.05 m clearance of engrais2 cannot take.
  // Slip correction: the lane centre moves a few centimetres per period at most, in every state.
  // When this cycle's rows agree on a centre k whole spacings (within slip_tolerance * d) from
  // the last one, each row was matched k slots off (row ends and stubs while turning at the
  // end of a lane): the lines are moved back to their slots. <= 0 disables.
  double slip_tolerance = 0.25;
  // Continuity: a found line whose lane centre lies farther than jump_gate from the last
  // cycle's, or whose angle is farther than jump_angle from the last field angle, is dropped
  // (a lone stub at a row end while the robot spins would otherwise move the whole selection
  // by half a lane, and the next cycle would match every row one slot off). When every found
  // line is dropped so for more than jump_relock_cycles in a row, they are taken as they are.
  double jump_gate = 0.2;   // m, <= 0 disables
  double jump_angle = 0.2;  // rad
  std::size_t jump_relock_cycles = 3;
  bool refine_spacing = true;
  double spacing_prior_weight = 200.0;
  double spacing_gate = 0.15;
};

class Selector {
 public:
  explicit Selector(SelectorParams params = {});

  // One control period: fused robot-frame lines in, the N slots out. `motion`: the robot's
  // motion since the previous period (odometry); when valid, the slots are first carried along
  // with it so that they are matched where the rows now are.
  // `points`: the period's fused points (robot frame), for the initialisation's check that no
  // row lies inside a lane; empty skips it.
  const Selection& update(const geometry::LineList& candidates, const Motion& motion = {},
                          const geometry::PointSet& points = {});

  // The robot has moved `lanes` lanes toward +y (> 0) or -y (< 0): re-index the slots so
  // that N/2-1 and N/2 are again the rows either side of it; new outer slots are predicted.
  void shift_lanes(int lanes);

  // Re-seats every slot, as predicted rows, on a lane centred `centre` (perpendicular, > 0 when
  // left) with rows at `angle` (rad, robot frame) and the known row spacing; nothing while
  // initialising. For the lane estimate to carry rows that have long been out of view.
  void realign(double centre, double angle);
  // Forget everything, including the row spacing.
  void reset();

  const Selection& selection() const { return sel_; }
  // While initialising: what the last period's lines looked like and why no pair qualified,
  // in words for a person (empty once tracking).
  const std::string& init_note() const { return init_note_; }
  bool initialised() const { return sel_.status != TrackStatus::Initialising; }
  const SelectorParams& params() const { return params_; }

 private:
  void initialise(const geometry::LineList& candidates, const geometry::PointSet& points);
  // Whether a row lies between the lines at offsets `a` and `b` along slope `slope`
  // (init_interior_band, _ratio, _contrast); `plants`: the period's points, one per occupied
  // plant-sized cell.
  // Only plants from x_from to x_to (robot frame) count: where the two rows run side by side.
  bool row_inside(const geometry::PointSet& plants, double slope, double a, double b, double x_from,
                  double x_to) const;
  void apply_motion(const Motion& motion);
  void count_miss();
  void track(const geometry::LineList& candidates);
  void correct_slip();
  void reject_inconsistent();
  void reject_jumps();
  void refine_spacing();
  void predict_missing(double field_slope);
  // Slot i's row predicted from a lane centred `centre` (perpendicular offset) with rows of
  // slope `slope`, the known spacing apart.
  SelectedLine predicted_slot(double centre, double slope, std::size_t i) const;

  SelectorParams params_;
  Selection sel_;
  std::string init_note_;
  std::vector<double> init_slopes_;
  std::vector<double> init_spacings_;
  std::optional<double> last_centre_;  // lane centre of the last cycle with rows found
  std::optional<double> last_angle_;   // field angle of that cycle, rad
  std::size_t jump_cycles_ = 0;
  bool motion_known_ = false;        // this period's motion was valid
  double unmatched_distance_ = 0.0;  // m driven since the last match
  double unmatched_turn_ = 0.0;      // rad turned since the last match
  double spacing_info_ = 0.0;        // information of the refined spacing so far
  double spacing_weighted_ = 0.0;    // its information-weighted sum
};

}  // namespace engrais::navigation
