// Lane-following and lane-change state machine.
//
// The robot never turns around: lanes alternate forward and backward. Default (lane_shift_side =
// +1): lane 0 FORWARD; at its far end LEFT turn = spin clockwise until the rows read
// +turn_begin_angle, reverse diagonally toward +y until the lane estimate says the robot is
// centred in the next lane, spin back to turn_merge_angle; drive that lane BACKWARD; at the near
// end RIGHT turn = spin counter-clockwise, drive forward diagonally, spin back; and so on, one
// lane toward +y each time, until END after `turn_times` lanes. A lane pattern (see
// parse_lane_pattern) instead says how many lanes to the left or right of the direction of
// travel each turn goes. Every motion ends in LinearStop or AngularStop, left only once the
// robot has really stopped. The turns are driven on the lane estimate (odometry corrected by
// whatever rows are in view), so the rows may leave the lidars' view during them.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engrais/navigation/control_inputs.hpp"
#include "engrais/navigation/path_clearance.hpp"
#include "engrais/navigation/row_direction.hpp"
#include "engrais/navigation/row_direction_memory.hpp"
#include "engrais/navigation/types.hpp"

namespace engrais::navigation {

enum class FsmState {
  Initial,
  EntryTurn,
  EntryDrive,
  EntryBack,
  Forward,
  Backward,
  LinearStop,
  AngularStop,
  LeftTurnBegin,
  LeftTurnMid,
  LeftTurnMerge,
  RightTurnBegin,
  RightTurnMid,
  RightTurnMerge,
  End,
  Lost,
};

// The state's name ("Forward"), as logs, run outputs and graph parameters (a referee's
// end_states) write it; fsm_state_named is its inverse, nullopt for a name that is no state.
const char* to_string(FsmState s);
std::optional<FsmState> fsm_state_named(std::string_view name);
// Every state's name, comma separated, for an error about a name that is none.
std::string fsm_state_names();

// A lane pattern as the Field Robot Event writes it: "S-3L-2L-2R-1R-5L-F" (start, then after
// each row end enter the N-th lane to the left or right of the direction of travel, then
// finish). Returns the signed lane counts, + for left; throws std::invalid_argument naming the
// offending item.
std::vector<int> parse_lane_pattern(std::string_view pattern);

struct FsmParams {
  double body_length = 1.1;        // m
  double wheel_separation = 0.55;  // m, for the yaw rate of measured wheel speeds
  // End of row when every relevant row ends at least end_of_row_margin + body_length / 2
  // (= 1.45 m) behind the robot centre, end_of_row_hits cycles in a row.
  double end_of_row_margin = 0.9;
  int end_of_row_hits = 3;
  // With the window's points given, the lane is not finished while at least end_of_row_points
  // plants lie within end_of_row_band of one of those rows (found or predicted) less than the
  // end-of-row distance behind the robot: a row whose segment ahead the line finder missed
  // (a hole in engrais4 ends one segment, the next starts later) still holds the robot in the
  // lane. Weeds of the paper fields keep > 0.15 m from the rows.
  double end_of_row_band = 0.12;  // m
  int end_of_row_points = 3;
  // Before a lane change the robot also drives on until its centre will still be
  // turn_clearance beyond the row ends once the diagonal shift (d / tan(turn_begin_angle) along
  // the rows) is done, so the shift and the merge spin never reach the crop. 0 disables it.
  double turn_clearance = 0.8;                  // m
  double turn_begin_angle = 0.698131700797732;  // rad, 40 deg (pi / 4.5)
  double turn_merge_angle = 0.314159265358979;  // rad, 18 deg (pi / 10)
  // MID ends when the lane estimate puts the target lane's centre within mid_centre_precision
  // (perpendicular) of the robot.
  double mid_centre_precision = 0.03;  // m
  // Commands in the original's units (1 = 1 rad/s of a 0.22 m wheel), scaled by unit_speed.
  double spin_speed = 0.2;
  double mid_speed = 0.3;
  // The diagonal drives (the turns' MID and the entry's drive) hold their heading to the rows on
  // the estimate: at these slow speeds uneven slip and the motors' speed noise turn a robot
  // commanded straight by several degrees per metre, and a diagonal that slowly turns parallel
  // to the rows never reaches the next lane. Yaw rate = heading_gain * heading error, at most
  // max_heading_rate.
  double heading_gain = 0.5;      // 1/s
  double max_heading_rate = 0.1;  // rad/s
  // A MID that has driven overrun_factor times its planned diagonal (plus one body length)
  // without reaching the target lane stops and says so rather than drive on across the field.
  double overrun_factor = 2.0;
  double stop_counter_speed = 0.15;  // only applied with measured wheel speeds
  double unit_speed = 0.22;          // m/s per original unit
  int turn_times = 5;                // lanes to drive
  // Stop states: stopped when the speed estimate stays below these for stop_dwell seconds;
  // after stop_timeout of zero command the robot is taken as stopped anyway.
  double stop_linear_speed = 0.03;   // m/s
  double stop_angular_speed = 0.05;  // rad/s
  double stop_dwell = 0.5;           // s
  double stop_timeout = 3.0;         // s
  // The lane estimate's uncertainty decides how the robot drives on it: above slow_sigma (one
  // standard deviation of the lane centre) the speed falls linearly, to min_speed_factor at
  // stop_sigma; above stop_sigma the robot holds still until rows are seen again and agree with
  // the estimate (it resumes by itself). With odometry, 0.08 m is reached after about 5 m
  // without rows (lane_estimator.hpp's process noise), so 3 m holes in both rows are crossed;
  // without odometry after a few periods. A wheel then still has a few centimetres to the
  // plants of the narrowest lanes (0.9 m rows leave 0.10 m between a wheel and a row line).
  double slow_sigma = 0.04;  // m
  double stop_sigma = 0.08;  // m
  double min_speed_factor = 0.3;
  // Held still for this long without a usable estimate, the mission ends (state Lost): long
  // enough for a person or an animal to leave the rows' view, short enough that a robot that
  // really lost its field does not wait there for hours.
  double lost_timeout = 30.0;  // s
  // Creeping on an uncertain estimate. Where no plant is near (the headland, a long gap in both
  // rows, the run-out before the first plants) holding still cannot bring the rows back into
  // view, and crops cannot be touched by a robot whose path is empty: between stop_sigma and
  // blind_sigma the robot goes on at min_speed_factor, or its spin or turn goes on, as long as
  // every plant the lidars see keeps clear of the wheels (`path`, and entry_keepout for spins).
  // A plant in the way stops it, as above stop_sigma. 0.2 m is less than half the narrowest
  // lane's width (0.45 m), so the lane the estimate names is still the one the robot is in.
  // Points are needed for it (the selector's use_points); without them the robot holds still.
  double blind_sigma = 0.2;  // m
  PathClearance path;
  // Initial, while no pair of rows qualifies as the lane (the robot stands too far before the
  // rows, or too few plants are in view yet): the robot creeps straight ahead at approach_speed
  // with its path clear, approach_distance at most, until the selector finds its lane; it holds
  // still while the selector gathers its samples. 0 disables it.
  double approach_speed = 0.066;   // m/s, the headland turns' diagonal speed
  double approach_distance = 4.0;  // m: starts up to 3 m before the plants, and a margin
  // How the approach tells the rows' direction from the plants in view, to face along them
  // first and hold that heading while it creeps (the wheels' slip turns a straight creep by a
  // few milliradians per second). The plants of the last row_direction_memory seconds count
  // (row_direction_memory.hpp); 0 counts this period's alone.
  RowDirectionParams row_direction;
  double row_direction_memory = 2.0;  // s
  // Waiting in Initial this long without a lane, the robot says so (once, as a warning with what
  // it sees) and keeps waiting: a person may still move it or the rows may come into view.
  double acquire_timeout = 20.0;  // s
  // Entering a lane (the first, and each after a headland turn's merge) off its centre: with the
  // rows still ahead (no plant within entry_keepout of the robot centre: the wheels' contact
  // strips reach 0.41 m from it, so a spin in place touches none), a robot more than
  // entry_offset from the lane centre first spins to entry_angle, backs away from the rows
  // toward the centre until centred, and spins back, instead of steering in on the controller:
  // a wheel placed a few centimetres from a row would otherwise reach the first plants before
  // the robot has moved over. Backing away keeps the last spin at least as far from the plants
  // as the first. Among the plants already, the controller steers in as usual.
  double entry_offset = 0.03;  // m
  // Likewise a robot turned more than entry_heading from the rows (it only spins along them):
  // 0.1 rad sends a wheel 5 cm sideways over the half metre before the first plants.
  double entry_heading = 0.05;  // rad
  double entry_angle = 0.35;    // rad
  double entry_keepout = 0.5;   // m
  int lane_shift_side = +1;     // +1: next lane toward +y (left); -1: toward -y
  // When not empty, replaces turn_times and lane_shift_side: one turn per entry, entering the
  // |n|-th lane to the left (n > 0) or right (n < 0) of the direction of travel at the row end.
  std::vector<int> pattern;
};

struct FsmOutput {
  WheelCommand command;  // m/s
  FsmState state = FsmState::Initial;
  bool transitioned = false;
  std::string reason;    // why the state changed, or why the robot is held still
  std::string warning;   // something a person should hear about, said once
  std::size_t lane = 0;  // lanes completed so far (0-based index of the current lane)
  std::optional<ControlInputs> inputs;
};

// The lane-following controller (the fuzzy controller) is not part of the state machine: each
// cycle the caller asks controller_inputs() what the controller must be given, has it answered
// (possibly by another component, on another board), and passes the answer to step().
class StateMachine {
 public:
  explicit StateMachine(FsmParams params);

  // The lane-following controller's inputs for the coming step() with the same selection and
  // lane_inputs: the ratio and the field angle in the direction of travel (driving backward is
  // the forward problem seen from a frame turned by pi). nullopt when that step
  // will not follow a lane (another state, no usable selection, no control inputs), so the
  // controller need not be asked.
  std::optional<ControlInputs> controller_inputs(
      const Selection& sel, const std::optional<ControlInputs>& lane_inputs = std::nullopt) const;

  // One control cycle. `time` in seconds from the caller's clock (never the wall clock);
  // `row_spacing` is the selector's d; `controller` the controller's answer (forward frame,
  // m/s) to controller_inputs(), nullopt when it gave none (the robot is then held still);
  // `measured` optional wheel odometry for the stop states.
  // `lane_inputs`, when given, replaces compute_control_inputs(sel) for lane following (the
  // filtered lane estimate of LaneGuidance); the selection still drives every other decision.
  FsmOutput step(double time, const Selection& sel, double row_spacing,
                 const std::optional<WheelCommand>& controller,
                 const std::optional<WheelSpeeds>& measured = std::nullopt,
                 const std::optional<ControlInputs>& lane_inputs = std::nullopt,
                 const geometry::PointSet* points = nullptr);

  FsmState state() const { return state_; }
  // +1 while following a lane forward, -1 backward, 0 in any other state.
  int lane_motion() const {
    return state_ == FsmState::Forward ? +1 : state_ == FsmState::Backward ? -1 : 0;
  }
  std::size_t lane() const { return lane_; }
  const FsmParams& params() const { return params_; }

  // Distance past the row ends (m) at which the current lane counts as finished.
  double end_of_row_distance(double row_spacing) const;
  // Lanes to drive in all.
  std::size_t lanes_to_drive() const;
  // The coming turn at the end of the current lane, in lanes toward +y (0 after the last lane).
  int next_turn() const;

 private:
  struct StopSample {
    double time = 0.0;
    std::vector<std::optional<double>> near_x;  // per slot, nearest row end x
    std::vector<std::optional<double>> offset;  // per slot, perpendicular offset
    std::optional<double> angle;
  };

  void go(FsmState next, double time, const std::string& why, FsmOutput& out);
  void enter_stop(FsmState stop, FsmState pending, double time, const std::string& why,
                  FsmOutput& out);
  // A tracking selection with a valid estimate within `sigma` and no corrupt row.
  static bool estimate_within(const Selection& sel, double sigma);
  bool usable(const Selection& sel) const;
  // Usable only for creeping: above stop_sigma, within blind_sigma.
  bool creep_allowed(const Selection& sel) const;
  // Holds still, with the reason, when a command of a creeping robot would reach a plant.
  bool creep_blocked(const Selection& sel, FsmOutput& out) const;
  // Distance to the nearest plant of a row in the wheels' path (path.hpp's nearest_in_path):
  // with the rows' direction known, a plant counts only with its row among `objects` (RowBands).
  std::optional<double> row_plant_in_path(int direction, std::optional<double> row_direction,
                                          const geometry::PointSet& objects) const;
  void approach(double time, const Selection& sel, const std::optional<WheelSpeeds>& measured,
                FsmOutput& out);
  double speed_factor(const Selection& sel) const;
  static std::optional<ControlInputs> inputs_of(const Selection& sel,
                                                const std::optional<ControlInputs>& lane_inputs);
  void lane_state(double time, const Selection& sel, double d,
                  const std::optional<WheelCommand>& controller, FsmOutput& out);
  void stop_state(double time, const Selection& sel, const std::optional<WheelSpeeds>& measured,
                  FsmOutput& out);
  void begin_state(double time, const Selection& sel, FsmOutput& out);
  void mid_state(double time, const Selection& sel, FsmOutput& out);
  void merge_state(double time, const Selection& sel, FsmOutput& out);
  // Starts the entry manoeuvre when it is needed and safe; otherwise returns why not.
  std::string start_state(double time, const Selection& sel, FsmOutput& out);
  void entry_state(double time, const Selection& sel, FsmOutput& out);
  FsmState lane_following() const {
    return last_motion_ > 0 ? FsmState::Forward : FsmState::Backward;
  }
  bool end_of_row(const Selection& sel, double d, double& extreme);
  // x of a row plant (robot frame) that the coming turn's diagonal or its merge spin would reach,
  // from where the robot stands; nullopt when the way is clear.
  std::optional<double> turn_path_blocked(const Selection& sel, double d) const;
  std::vector<std::size_t> end_of_row_slots(const Selection& sel) const;
  int turn_side() const { return turn_lanes_ > 0 ? +1 : -1; }  // toward +y or -y
  int turn_sign() const { return last_motion_ * turn_side(); }
  bool last_lane() const { return lane_ + 1 >= lanes_to_drive(); }
  WheelCommand spin(int clockwise) const;
  // Straight at v (m/s) with the yaw rate that turns the rows' angle toward `angle`.
  WheelCommand hold_heading(double v, double angle, double rows_angle) const;
  // The path to keep clear when the motion ends `travel` m ahead: no farther than that (plus the
  // margin), no farther than path.lookahead.
  PathClearance path_up_to(double travel) const;

  FsmParams params_;
  FsmState state_ = FsmState::Initial;
  FsmState pending_ = FsmState::Initial;
  int last_motion_ = +1;  // +1 forward, -1 backward
  std::size_t lane_ = 0;
  int end_hits_ = 0;
  std::optional<double> row_end_;  // the lane's row end, as progress along it (m)
  long row_end_lane_ = 0;          // the selection's lane index row_end_ belongs to
  bool entry_check_ = false;       // the coming lane following first checks the entry
  int entry_side_ = 0;             // +1: the entry moves toward the lane centre on the left
  int turn_lanes_ = 0;             // the turn under way, lanes toward +y
  long target_lane_ = 0;           // the selection's lane index the turn ends in
  std::optional<double> unusable_since_;
  std::optional<double> waiting_since_;  // first step in Initial
  std::optional<double> last_step_;      // time of the previous step
  std::size_t last_init_samples_ = 0;
  double approached_ = 0.0;          // m crept forward in Initial
  double approach_commanded_ = 0.0;  // m/s, the creep speed commanded by the last step
  WheelCommand last_command_;        // what the last step commanded
  RowDirectionMemory row_memory_;
  // The rows' direction (robot frame) last seen while creeping, turned with the robot since.
  std::optional<double> row_heading_;
  bool acquire_warned_ = false;
  double entered_at_ = 0.0;
  std::vector<StopSample> stop_samples_;
  std::optional<double> below_since_;
  const geometry::PointSet* points_ = nullptr;  // this step's window, robot frame
};

}  // namespace engrais::navigation
