#include "engrais/navigation/fsm.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace engrais::navigation {

const char* to_string(FsmState s) {
  switch (s) {
    case FsmState::Initial:
      return "Initial";
    case FsmState::EntryTurn:
      return "EntryTurn";
    case FsmState::EntryDrive:
      return "EntryDrive";
    case FsmState::EntryBack:
      return "EntryBack";
    case FsmState::Forward:
      return "Forward";
    case FsmState::Backward:
      return "Backward";
    case FsmState::LinearStop:
      return "LinearStop";
    case FsmState::AngularStop:
      return "AngularStop";
    case FsmState::LeftTurnBegin:
      return "LeftTurnBegin";
    case FsmState::LeftTurnMid:
      return "LeftTurnMid";
    case FsmState::LeftTurnMerge:
      return "LeftTurnMerge";
    case FsmState::RightTurnBegin:
      return "RightTurnBegin";
    case FsmState::RightTurnMid:
      return "RightTurnMid";
    case FsmState::RightTurnMerge:
      return "RightTurnMerge";
    case FsmState::End:
      return "End";
    case FsmState::Lost:
      return "Lost";
  }
  return "Unknown";
}

std::optional<FsmState> fsm_state_named(std::string_view name) {
  for (int i = 0; i <= static_cast<int>(FsmState::Lost); ++i) {
    const auto s = static_cast<FsmState>(i);
    if (name == to_string(s)) return s;
  }
  return std::nullopt;
}

std::string fsm_state_names() {
  std::string names;
  for (int i = 0; i <= static_cast<int>(FsmState::Lost); ++i)
    names += (i == 0 ? "" : ", ") + std::string(to_string(static_cast<FsmState>(i)));
  return names;
}

std::vector<int> parse_lane_pattern(std::string_view pattern) {
  std::vector<std::string_view> items;
  std::size_t start = 0;
  while (start <= pattern.size()) {
    const std::size_t dash = pattern.find('-', start);
    const std::size_t end = dash == std::string_view::npos ? pattern.size() : dash;
    items.push_back(pattern.substr(start, end - start));
    if (dash == std::string_view::npos) break;
    start = dash + 1;
  }
  const auto bad = [&](std::size_t i, const std::string& why) {
    throw std::invalid_argument("lane pattern '" + std::string(pattern) + "', item " +
                                std::to_string(i + 1) + " ('" + std::string(items[i]) +
                                "'): " + why);
  };
  if (items.size() < 2 || items.front() != "S" || items.back() != "F")
    throw std::invalid_argument("lane pattern '" + std::string(pattern) +
                                "': must start with S and end with F, items joined by '-'");
  std::vector<int> turns;
  for (std::size_t i = 1; i + 1 < items.size(); ++i) {
    const std::string_view item = items[i];
    if (item.size() < 2) bad(i, "expected a lane count and L or R, e.g. 2L");
    const char side = item.back();
    if (side != 'L' && side != 'R') bad(i, "must end with L or R");
    int n = 0;
    for (const char ch : item.substr(0, item.size() - 1)) {
      if (ch < '0' || ch > '9') bad(i, "the lane count must be a whole number");
      n = n * 10 + (ch - '0');
      if (n > 99) bad(i, "more than 99 lanes");
    }
    if (n == 0) bad(i, "the lane count must be at least 1");
    turns.push_back(side == 'L' ? n : -n);
  }
  return turns;
}

namespace {

std::string fmt(const char* f, double a, double b = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

constexpr double kDeg = 57.29577951308232;

// Row end nearest the robot: the segment end with the smaller Euclidean norm.
double near_end_x(const geometry::Line& l) {
  const double n0 = std::hypot(l.x_min, l.y_at(l.x_min));
  const double n1 = std::hypot(l.x_max, l.y_at(l.x_max));
  return n0 <= n1 ? l.x_min : l.x_max;
}

}  // namespace

StateMachine::StateMachine(FsmParams params)
    : params_(std::move(params)), row_memory_({params_.row_direction_memory}) {
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(params_.body_length) || !positive(params_.wheel_separation) ||
      !positive(params_.turn_begin_angle) || !(params_.turn_merge_angle >= 0.0) ||
      params_.turn_merge_angle >= params_.turn_begin_angle || !positive(params_.unit_speed) ||
      !positive(params_.stop_dwell) || params_.stop_timeout < params_.stop_dwell ||
      !positive(params_.lost_timeout) || !positive(params_.acquire_timeout) ||
      !positive(params_.slow_sigma) || !(params_.stop_sigma > params_.slow_sigma) ||
      !std::isfinite(params_.stop_sigma) ||
      !(params_.min_speed_factor > 0.0 && params_.min_speed_factor <= 1.0) ||
      params_.end_of_row_hits < 1 || params_.turn_times < 1 ||
      (params_.lane_shift_side != 1 && params_.lane_shift_side != -1) ||
      std::count(params_.pattern.begin(), params_.pattern.end(), 0) > 0 ||
      !(params_.blind_sigma >= params_.stop_sigma) || !std::isfinite(params_.blind_sigma) ||
      !(params_.approach_distance >= 0.0) || !std::isfinite(params_.approach_distance) ||
      (params_.approach_distance > 0.0 && !positive(params_.approach_speed)) ||
      !positive(params_.path.wheel_outer) || !(params_.path.margin >= 0.0) ||
      !positive(params_.path.lookahead) || !(params_.heading_gain >= 0.0) ||
      !(params_.max_heading_rate >= 0.0) || !(params_.overrun_factor >= 1.0))
    throw std::invalid_argument(
        "fsm: inconsistent FsmParams (positive sizes and speeds, 0 <= turn_merge_angle < "
        "turn_begin_angle, stop_timeout >= stop_dwell, 0 < slow_sigma < stop_sigma, "
        "min_speed_factor in (0, 1], end_of_row_hits/turn_times >= 1, lane_shift_side = +-1, no "
        "0 in the lane pattern, blind_sigma >= stop_sigma, approach_distance >= 0 with a "
        "positive approach_speed, positive path sizes, heading_gain and max_heading_rate >= 0, "
        "overrun_factor >= 1)");
}

bool StateMachine::estimate_within(const Selection& sel, double sigma) {
  if (sel.status == TrackStatus::Initialising || !sel.estimate.valid ||
      !(sel.estimate.centre_sigma <= sigma))
    return false;
  // A corrupt row makes the whole selection suspect: hold still rather than trust the rest.
  for (const auto& s : sel.lines)
    if (s.found && (!std::isfinite(s.line.slope) || !std::isfinite(s.line.intercept))) return false;
  return true;
}

bool StateMachine::usable(const Selection& sel) const {
  return estimate_within(sel, params_.stop_sigma);
}

bool StateMachine::creep_allowed(const Selection& sel) const {
  return estimate_within(sel, params_.blind_sigma);
}

bool StateMachine::creep_blocked(const Selection& sel, FsmOutput& out) const {
  const WheelCommand& c = out.command;
  const std::optional<double> row_direction =
      sel.estimate.valid ? std::optional<double>(sel.estimate.angle) : std::nullopt;
  if (!points_ || (c.left == 0.0 && c.right == 0.0)) return false;
  const double v = 0.5 * (c.left + c.right);
  const double turn = 0.5 * std::abs(c.right - c.left);
  if (std::abs(v) > turn) {
    const int direction = v > 0.0 ? +1 : -1;
    // As before the rows: a plant of a row holds the robot, a weed beside the few weeds that
    // line up with it does not (the lane's rows in view give the bands their measure); a weed
    // with one neighbour along the rows would hold it until Lost, 30 s later.
    const geometry::PointSet objects =
        row_direction ? one_point_per_object(*points_, params_.row_direction.object_cell)
                      : geometry::PointSet{};
    if (const auto d = row_plant_in_path(direction, row_direction, objects)) {
      out.reason = fmt(direction > 0 ? "a plant %.2f m ahead in the wheels' path"
                                     : "a plant %.2f m behind in the wheels' path",
                       *d);
      return true;
    }
    return false;
  }
  if (const auto r = nearest_within(*points_, params_.entry_keepout)) {
    out.reason = fmt("a plant %.2f m away, within reach of a spin", *r);
    return true;
  }
  return false;
}

std::optional<double> StateMachine::row_plant_in_path(int direction,
                                                      std::optional<double> row_direction,
                                                      const geometry::PointSet& objects) const {
  if (!row_direction) return nearest_in_path(*points_, direction, params_.path);
  const RowBands bands(objects, *row_direction, params_.path.row_band);
  return nearest_in_path(*points_, direction, params_.path, row_direction, &bands);
}

void StateMachine::approach(double time, const Selection& sel,
                            const std::optional<WheelSpeeds>& measured, FsmOutput& out) {
  if (!(params_.approach_distance > 0.0) || !points_) return;
  Motion moved;  // invalid: the first step, or a gap too long to carry the plants across
  if (last_step_ && time > *last_step_ && time - *last_step_ <= 1.0) {
    const double dt = time - *last_step_;
    const bool wheels = measured && std::isfinite(measured->left) && std::isfinite(measured->right);
    moved = wheels
                ? arc_motion(measured->left, measured->right, dt, params_.wheel_separation)
                : arc_motion(last_command_.left, last_command_.right, dt, params_.wheel_separation);
    approached_ += wheels ? moved.distance : dt * approach_commanded_;
  }
  approach_commanded_ = 0.0;
  row_memory_.update(time, moved, *points_, params_.row_direction.object_cell);
  if (row_heading_) {
    if (moved.valid)
      *row_heading_ -= moved.dyaw;
    else
      row_heading_.reset();
  }
  if (sel.status != TrackStatus::Initialising) {
    row_heading_.reset();
    return;
  }
  if (sel.rejected_inputs > 0) {
    out.reason += "; corrupt lidar data: not creeping on";
    return;
  }
  // Creeping closer helps only when plants are in view ahead, too few or too far to make a lane:
  // with nothing in view the robot was not put before a field.
  if (std::none_of(points_->begin(), points_->end(), [](const auto& p) { return p.x > 0.0; })) {
    out.reason += "; no plant in view ahead";
    return;
  }
  if (sel.init_samples > last_init_samples_) {
    out.reason += "; holding still while the lane is confirmed";
    return;
  }
  if (approached_ >= params_.approach_distance) {
    out.reason += fmt("; crept %.1f m without finding a lane", approached_);
    return;
  }
  // Creep along the rows, not across them: a robot turned 0.3 rad drifts 0.3 m sideways per
  // metre, which takes it out of a narrow lane before it has found it. The rows' direction
  // comes from the plants themselves: the lines the selector sees before it has a lane are as
  // often weed lines or lines across the rows, sparse rows giving a few plants per line.
  // Before sparse rows the direction is seen in some periods and not in others; the rows do not
  // move, so once seen it is carried on the robot's own turning. A robot put down 0.3 rad off
  // that crept on straight whenever a period showed no direction drifted 0.3 m sideways in a
  // metre, onto a row, where no lane can be found and the first plant holds it for good.
  const geometry::PointSet& objects = row_memory_.objects();
  if (const auto seen = row_direction_of_objects(objects, params_.row_direction))
    row_heading_ = seen;
  const std::optional<double> heading = row_heading_;
  if (heading && std::abs(*heading) > params_.entry_heading) {
    if (const auto r = nearest_within(*points_, params_.entry_keepout)) {
      out.reason += fmt("; a plant %.2f m away, within reach of a spin: not turning", *r);
      return;
    }
    out.command = spin(*heading > 0.0 ? -1 : +1);
    out.reason += fmt("; turning along the rows in view (%.1f deg)", *heading * kDeg);
    return;
  }
  // With the rows' direction seen, only a plant of a row holds the robot: a lone weed before
  // the rows, where no crop row runs under the wheels, would hold it for good (weeds do not move).
  if (const auto d = row_plant_in_path(+1, heading, objects)) {
    out.reason += fmt("; a plant %.2f m ahead in the wheels' path: not creeping on", *d);
    return;
  }
  approach_commanded_ = params_.approach_speed;
  out.command = heading ? hold_heading(approach_commanded_, 0.0, *heading)
                        : WheelCommand{approach_commanded_, approach_commanded_};
  out.reason += fmt("; creeping forward to bring the rows into view (%.1f of %.1f m)", approached_,
                    params_.approach_distance);
}

double StateMachine::speed_factor(const Selection& sel) const {
  const double sigma = sel.estimate.centre_sigma;
  if (!(sigma > params_.slow_sigma)) return 1.0;
  const double f = 1.0 - (1.0 - params_.min_speed_factor) * (sigma - params_.slow_sigma) /
                             (params_.stop_sigma - params_.slow_sigma);
  return std::clamp(f, params_.min_speed_factor, 1.0);
}

std::size_t StateMachine::lanes_to_drive() const {
  return params_.pattern.empty() ? static_cast<std::size_t>(params_.turn_times)
                                 : params_.pattern.size() + 1;
}

int StateMachine::next_turn() const {
  if (last_lane()) return 0;
  if (params_.pattern.empty()) return params_.lane_shift_side;
  // Left of the direction of travel is +y driving forward, -y driving backward.
  return params_.pattern[lane_] * last_motion_;
}

double StateMachine::end_of_row_distance(double d) const {
  const double base = params_.end_of_row_margin + 0.5 * params_.body_length;
  if (last_lane() || params_.turn_clearance <= 0.0 || !(d > 0.0)) return base;
  // The diagonal shift covers |lanes| d across the rows, so this much along them.
  const double shift = std::abs(next_turn()) * d / std::tan(params_.turn_begin_angle);
  return std::max(base, params_.turn_clearance + shift);
}

WheelCommand StateMachine::spin(int clockwise) const {
  const double v = params_.spin_speed * params_.unit_speed;
  return clockwise > 0 ? WheelCommand{v, -v} : WheelCommand{-v, v};
}

PathClearance StateMachine::path_up_to(double travel) const {
  PathClearance c = params_.path;
  c.lookahead = std::clamp(travel + c.margin, c.margin, c.lookahead);
  return c;
}

WheelCommand StateMachine::hold_heading(double v, double angle, double rows_angle) const {
  // The rows' angle falls as the robot turns counter-clockwise (right wheel faster).
  const double rate = std::clamp(params_.heading_gain * (rows_angle - angle),
                                 -params_.max_heading_rate, params_.max_heading_rate);
  const double dv = 0.5 * rate * params_.wheel_separation;
  return WheelCommand{v - dv, v + dv};
}

void StateMachine::go(FsmState next, double time, const std::string& why, FsmOutput& out) {
  out.transitioned = true;
  out.reason = std::string(to_string(state_)) + " -> " + to_string(next) + ": " + why;
  state_ = next;
  entered_at_ = time;
  if (next == FsmState::Forward || next == FsmState::Backward) {
    end_hits_ = 0;
    row_end_.reset();
  }
}

void StateMachine::enter_stop(FsmState stop, FsmState pending, double time, const std::string& why,
                              FsmOutput& out) {
  pending_ = pending;
  stop_samples_.clear();
  below_since_.reset();
  go(stop, time, why + " (then " + to_string(pending) + ")", out);
}

std::vector<std::size_t> StateMachine::end_of_row_slots(const Selection& sel) const {
  const std::size_t n = sel.lines.size();
  const std::size_t half = n / 2;
  std::vector<std::size_t> slots{half - 1, half};
  // Before a change to the adjacent lane its far row matters too: the merge spin happens next
  // to it.
  const int turn = next_turn();
  if (turn != 0 && n >= 4) slots.push_back(turn > 0 ? half - 2 : half + 1);
  return slots;
}

bool StateMachine::end_of_row(const Selection& sel, double d, double& extreme) {
  const auto slots = end_of_row_slots(sel);
  const double dist = end_of_row_distance(d);
  bool any = false;
  double seen = last_motion_ > 0 ? -1e300 : 1e300;
  for (std::size_t i : slots) {
    const auto& s = sel.lines[i];
    if (!s.found) continue;  // predicted or held lines carry no extent
    any = true;
    seen = last_motion_ > 0 ? std::max(seen, s.line.x_max) : std::min(seen, s.line.x_min);
  }
  // Where the rows end, as progress along the lane in the direction of travel: the rows in view
  // decide, and the last ones seen are remembered, so that sparse rows whose last plants no
  // longer make a line still end the lane once the robot has driven past them on odometry.
  if (sel.lane_index != row_end_lane_) row_end_.reset();
  row_end_lane_ = sel.lane_index;
  const double progress = last_motion_ * sel.estimate.along;
  if (any) {
    const double end = progress + last_motion_ * seen;
    row_end_ = end;
  }
  if (!row_end_) return false;
  extreme = last_motion_ * (*row_end_ - progress);
  if (!(*row_end_ - progress <= -dist)) return false;
  if (points_ && !points_->empty() && params_.end_of_row_points > 0) {
    int near = 0;
    for (const auto& p : *points_) {
      if (last_motion_ * p.x <= -dist) continue;
      for (std::size_t i : slots) {
        const auto& l = sel.lines[i].line;
        if (std::isfinite(l.slope) && std::isfinite(l.intercept) &&
            l.distance_to(p) <= params_.end_of_row_band) {
          ++near;
          break;
        }
      }
      if (near >= params_.end_of_row_points) return false;
    }
  }
  if (const auto blocking = turn_path_blocked(sel, d)) {
    extreme = *blocking;
    return false;
  }
  return true;
}

std::optional<double> StateMachine::turn_path_blocked(const Selection& sel, double d) const {
  const int turn = next_turn();
  if (turn == 0 || !points_ || !sel.estimate.valid || !(d > 0.0)) return std::nullopt;
  // The coming turn from here: spin until the rows read g * turn_begin_angle, then drive
  // against the direction of travel for the planned diagonal, then spin back. Ragged row ends
  // put plants of a longer row there: the lane goes on until none is in the way.
  const int g = last_motion_ * (turn > 0 ? +1 : -1);
  const double heading = sel.estimate.angle - g * params_.turn_begin_angle;
  const double length =
      std::abs(static_cast<double>(turn)) * d / std::sin(params_.turn_begin_angle);
  const double mx = -last_motion_ * std::cos(heading), my = -last_motion_ * std::sin(heading);
  const double half_width = params_.path.wheel_outer + params_.path.margin;
  const double end_x = length * mx, end_y = length * my;
  for (std::size_t i = 0; i < points_->size(); ++i) {
    const auto& p = (*points_)[i];
    const double along = p.x * mx + p.y * my;
    const double across = -p.x * my + p.y * mx;
    const bool in_strip = along >= 0.0 && along <= length && std::abs(across) <= half_width;
    const bool in_merge = std::hypot(p.x - end_x, p.y - end_y) < params_.entry_keepout;
    if ((in_strip || in_merge) && on_a_row(*points_, i, sel.estimate.angle, params_.path))
      return p.x;
  }
  return std::nullopt;
}

std::optional<ControlInputs> StateMachine::inputs_of(
    const Selection& sel, const std::optional<ControlInputs>& lane_inputs) {
  if (lane_inputs) return lane_inputs;
  // Without lane guidance, the estimate's centre and angle as they are.
  const LaneState& e = sel.estimate;
  if (e.valid && sel.row_spacing > 0.0) {
    const double half_d = 0.5 * sel.row_spacing;
    if (const auto ratio = lane_ratio(half_d + e.centre, half_d - e.centre))
      return ControlInputs{*ratio, e.angle};
    return std::nullopt;
  }
  return compute_control_inputs(sel);
}

std::optional<ControlInputs> StateMachine::controller_inputs(
    const Selection& sel, const std::optional<ControlInputs>& lane_inputs) const {
  const int motion = lane_motion();
  // While creeping on an uncertain estimate the controller still steers; step() decides whether
  // the way is clear.
  if (motion == 0 || !(usable(sel) || creep_allowed(sel))) return std::nullopt;
  auto inputs = inputs_of(sel, lane_inputs);
  if (inputs) inputs->angle *= motion;
  return inputs;
}

FsmOutput StateMachine::step(double time, const Selection& sel, double row_spacing,
                             const std::optional<WheelCommand>& controller,
                             const std::optional<WheelSpeeds>& measured,
                             const std::optional<ControlInputs>& lane_inputs,
                             const geometry::PointSet* points) {
  FsmOutput out;
  points_ = points;
  out.inputs = inputs_of(sel, lane_inputs);
  const double d = row_spacing > 0.0 ? row_spacing : sel.row_spacing;

  if (state_ == FsmState::End || state_ == FsmState::Lost) {
    // Terminal: wheels stay at zero.
  } else if (!std::isfinite(time)) {
    out.reason = "non-finite time: holding still";
  } else if (state_ == FsmState::Initial) {
    if (sel.status == TrackStatus::Tracking && sel.has_found() && sel.lines.size() >= 2) {
      const std::size_t half = sel.lines.size() / 2;
      double front = -1e300;
      bool any = false;
      for (std::size_t i : {half - 1, half})
        if (sel.lines[i].found) front = std::max(front, sel.lines[i].line.x_max), any = true;
      if (!any)
        for (const auto& s : sel.lines)
          if (s.found) front = std::max(front, s.line.x_max);
      last_motion_ = front >= 0.0 ? +1 : -1;
      const std::string direct = start_state(time, sel, out);
      if (!out.transitioned)
        go(lane_following(), time, fmt("rows ahead end at x = %.2f m", front) + direct, out);
    } else {
      if (!waiting_since_) waiting_since_ = time;
      out.reason = std::string("waiting for a lane (selector ") + to_string(sel.status) +
                   (sel.note.empty() ? std::string() : ": " + sel.note) + ")";
      approach(time, sel, measured, out);
      if (!acquire_warned_ && time - *waiting_since_ >= params_.acquire_timeout) {
        acquire_warned_ = true;
        out.warning = fmt("no lane acquired after %.0f s: ", time - *waiting_since_) +
                      (sel.note.empty() ? std::string(to_string(sel.status)) : sel.note) +
                      "; the robot stays stopped";
      }
    }
  } else {
    bool ok = false;
    const bool trusted = usable(sel);
    const bool creeping = !trusted && points_ && creep_allowed(sel);
    if (trusted || creeping) {
      switch (state_) {
        case FsmState::Forward:
        case FsmState::Backward:
          lane_state(time, sel, d, controller, out);
          ok = out.reason.empty() || out.transitioned;
          break;
        case FsmState::LinearStop:
        case FsmState::AngularStop:
          stop_state(time, sel, measured, out);
          ok = true;
          break;
        case FsmState::LeftTurnBegin:
        case FsmState::RightTurnBegin:
          begin_state(time, sel, out);
          ok = true;
          break;
        case FsmState::LeftTurnMid:
        case FsmState::RightTurnMid:
          mid_state(time, sel, out);
          ok = out.reason.empty() || out.transitioned;
          break;
        case FsmState::LeftTurnMerge:
        case FsmState::RightTurnMerge:
          merge_state(time, sel, out);
          ok = true;
          break;
        case FsmState::EntryTurn:
        case FsmState::EntryDrive:
        case FsmState::EntryBack:
          entry_state(time, sel, out);
          ok = out.reason.empty() || out.transitioned;
          break;
        default:
          break;
      }
      if (creeping && ok && !out.transitioned) {
        const std::string uncertain =
            fmt("lane centre uncertain to %.3f m after %.1f m without rows",
                sel.estimate.centre_sigma, sel.estimate.unobserved);
        if (creep_blocked(sel, out)) {
          ok = false;
          out.command = {};
          out.reason += ", " + uncertain;
        } else if (out.reason.empty()) {
          out.reason = "creeping: " + uncertain + ", no plant in the way";
        }
      }
    } else if (state_ == FsmState::LinearStop || state_ == FsmState::AngularStop) {
      // Already commanding zero: the stop can still end on its timeout without lines.
      stop_state(time, sel, measured, out);
      ok = true;
    }
    if (ok) {
      unusable_since_.reset();
    } else {
      // Never drive blind: zero now, and give up once it has lasted lost_timeout.
      out.command = {};
      if (!unusable_since_) unusable_since_ = time;
      const std::string why =
          out.reason.empty()
              ? std::string("rows lost (selector ") + to_string(sel.status) + ", " +
                    std::to_string(sel.found_count) + " found, " +
                    (sel.estimate.valid
                         ? fmt("lane centre uncertain to %.3f m after %.1f m without rows)",
                               sel.estimate.centre_sigma, sel.estimate.unobserved)
                         : std::string("no lane estimate)"))
              : out.reason;
      if (time - *unusable_since_ >= params_.lost_timeout) {
        out.reason.clear();
        go(FsmState::Lost, time, why + fmt(" for %.2f s", time - *unusable_since_), out);
      } else {
        out.reason = "holding still: " + why;
      }
    }
  }
  if (state_ == FsmState::End || state_ == FsmState::Lost) out.command = {};
  points_ = nullptr;
  last_step_ = time;
  last_command_ = out.command;
  last_init_samples_ = sel.init_samples;
  out.state = state_;
  out.lane = lane_;
  return out;
}

void StateMachine::lane_state(double time, const Selection& sel, double d,
                              const std::optional<WheelCommand>& controller, FsmOutput& out) {
  last_motion_ = lane_motion();
  if (!out.inputs) {
    out.reason = "no control inputs from the centre rows";
    return;
  }
  // The controller answered controller_inputs(): the forward problem, whatever the direction.
  auto cmd = controller;
  if (!cmd || !std::isfinite(cmd->left) || !std::isfinite(cmd->right)) {
    out.reason = "fuzzy controller gave no output";
    return;
  }
  double extreme = 0.0;
  if (end_of_row(sel, d, extreme))
    ++end_hits_;
  else
    end_hits_ = 0;  // consecutive hits only: one period that missed the rows ends no lane
  if (end_hits_ >= params_.end_of_row_hits) {
    end_hits_ = 0;
    turn_lanes_ = next_turn();
    target_lane_ = sel.lane_index + turn_lanes_;
    const FsmState next = last_lane()       ? FsmState::End
                          : turn_sign() > 0 ? FsmState::LeftTurnBegin
                                            : FsmState::RightTurnBegin;
    enter_stop(
        FsmState::LinearStop, next, time,
        fmt("end of row: rows end at x = %.2f m (limit %.2f m)", extreme, end_of_row_distance(d)),
        out);
    out.command = {};
    return;
  }
  if (last_motion_ < 0) *cmd = WheelCommand{-cmd->left, -cmd->right};
  const double f = speed_factor(sel);
  out.command = WheelCommand{f * cmd->left, f * cmd->right};
}

void StateMachine::stop_state(double time, const Selection& sel,
                              const std::optional<WheelSpeeds>& measured, FsmOutput& out) {
  out.command = {};
  const double elapsed = time - entered_at_;
  bool stopped = false;
  std::string why;
  if (measured && std::isfinite(measured->left) && std::isfinite(measured->right)) {
    const double v = std::max(std::abs(measured->left), std::abs(measured->right));
    const double yaw_rate = (measured->right - measured->left) / params_.wheel_separation;
    if (v <= params_.stop_linear_speed && std::abs(yaw_rate) <= params_.stop_angular_speed) {
      if (!below_since_) below_since_ = time;
    } else {
      below_since_.reset();
      if (state_ == FsmState::AngularStop && std::abs(yaw_rate) > params_.stop_angular_speed) {
        // Brake a residual spin actively, as the original did, but only on a measured rate.
        const double c = params_.stop_counter_speed * params_.unit_speed;
        out.command = yaw_rate > 0.0 ? WheelCommand{c, -c} : WheelCommand{-c, c};
      }
    }
    if (below_since_ && time - *below_since_ >= params_.stop_dwell) {
      stopped = true;
      why = fmt("stopped (wheels <= %.3f m/s for %.2f s)", params_.stop_linear_speed,
                time - *below_since_);
    }
  } else if (sel.status == TrackStatus::Tracking && sel.has_found()) {
    StopSample s;
    s.time = time;
    s.angle = field_angle(sel);
    for (const auto& l : sel.lines) {
      s.near_x.push_back(l.found ? std::optional<double>(near_end_x(l.line)) : std::nullopt);
      s.offset.push_back(l.found ? std::optional<double>(l.line.perpendicular_offset())
                                 : std::nullopt);
    }
    stop_samples_.push_back(std::move(s));
    // Compare with the latest sample at least stop_dwell old: a displacement over the whole
    // dwell, so a still robot reads as still without needing noise in the lines.
    const StopSample* ref = nullptr;
    for (const auto& p : stop_samples_)
      if (p.time <= time - params_.stop_dwell + 1e-9) ref = &p;
    if (ref) {
      const auto& now = stop_samples_.back();
      const double dt = now.time - ref->time;
      // Median over the rows seen in both samples, so one row's jumpy segment end does not
      // keep the robot waiting.
      std::vector<double> moves;
      for (std::size_t i = 0; i < now.near_x.size() && i < ref->near_x.size(); ++i) {
        if (!now.near_x[i] || !ref->near_x[i]) continue;
        moves.push_back(std::max(std::abs(*now.near_x[i] - *ref->near_x[i]),
                                 std::abs(*now.offset[i] - *ref->offset[i])));
      }
      const bool have_ang = now.angle && ref->angle;
      const double ang = have_ang ? std::abs(*now.angle - *ref->angle) / dt : 0.0;
      double lin = 0.0;
      if (!moves.empty()) {
        std::nth_element(moves.begin(),
                         moves.begin() + static_cast<std::ptrdiff_t>(moves.size() / 2),
                         moves.end());
        lin = moves[moves.size() / 2] / dt;
      }
      const bool lin_ok =
          state_ == FsmState::AngularStop || (!moves.empty() && lin <= params_.stop_linear_speed);
      if (have_ang && ang <= params_.stop_angular_speed && lin_ok) {
        stopped = true;
        why = fmt("stopped (rows move %.3f m/s, %.3f rad/s over the dwell)", lin, ang);
      }
    }
  }
  if (!stopped && elapsed >= params_.stop_timeout) {
    stopped = true;
    why = fmt("taken as stopped after %.2f s of zero command", elapsed);
  }
  if (!stopped) return;
  out.command = {};
  if (pending_ == FsmState::End) why += ": last lane done";
  if (entry_check_ && (pending_ == FsmState::Forward || pending_ == FsmState::Backward)) {
    entry_check_ = false;
    const std::string direct = start_state(time, sel, out);
    if (out.transitioned) return;
    why += direct;
  }
  go(pending_, time, why, out);
}

void StateMachine::begin_state(double time, const Selection& sel, FsmOutput& out) {
  const int g = turn_sign();
  const double angle = sel.estimate.angle;
  if (g * angle >= params_.turn_begin_angle) {
    enter_stop(FsmState::AngularStop, g > 0 ? FsmState::LeftTurnMid : FsmState::RightTurnMid, time,
               fmt("rows at %.1f deg", angle * kDeg), out);
    return;
  }
  out.command = spin(g > 0 ? +1 : -1);
}

void StateMachine::mid_state(double time, const Selection& sel, FsmOutput& out) {
  const LaneState& e = sel.estimate;
  const double d = sel.row_spacing;
  if (!(d > 0.0)) {
    out.reason = "row spacing unknown";
    return;
  }
  const int side = turn_side();
  // Perpendicular offset of the target lane's centre, positive while it is still ahead; the
  // selection re-indexes its lanes as the robot crosses them, so the target is whole lanes away
  // from the lane it now reports.
  const double remaining =
      side * (e.centre + static_cast<double>(target_lane_ - sel.lane_index) * d);
  if (remaining <= params_.mid_centre_precision) {
    const int g = turn_sign();
    enter_stop(FsmState::LinearStop, g > 0 ? FsmState::LeftTurnMerge : FsmState::RightTurnMerge,
               time,
               fmt("centred in the target lane (offset %.3f m, uncertain to %.3f m)", remaining,
                   e.centre_sigma),
               out);
    return;
  }
  // Back toward the rows along the turned heading: reverse after a forward lane and vice versa.
  const double speed = params_.mid_speed * params_.unit_speed;
  const double planned =
      std::abs(static_cast<double>(turn_lanes_)) * d / std::sin(params_.turn_begin_angle);
  const double driven = (time - entered_at_) * speed;
  if (driven > params_.overrun_factor * planned + params_.body_length) {
    out.reason =
        fmt("the turn has driven %.1f m of a planned %.1f m without reaching the target "
            "lane",
            driven, planned);
    return;
  }
  const int direction = -last_motion_;
  // Only what the wheels still cross matters: the diagonal ends next to the row ends of the
  // target lane, turn_clearance beyond them, and those plants are in the strip behind it.
  if (points_)
    if (const auto p =
            nearest_in_path(*points_, direction,
                            path_up_to(remaining / std::sin(params_.turn_begin_angle)), e.angle)) {
      out.reason = fmt("a plant %.2f m away in the turn's path", *p);
      return;
    }
  out.command = hold_heading(direction * speed, turn_sign() * params_.turn_begin_angle, e.angle);
}

std::string StateMachine::start_state(double time, const Selection& sel, FsmOutput& out) {
  const LaneState& e = sel.estimate;
  if (!e.valid) return "";
  if (!(std::abs(e.centre) > params_.entry_offset) && !(std::abs(e.angle) > params_.entry_heading))
    return fmt("; lane centre %.3f m to the side, rows at %.1f deg", e.centre, e.angle * kDeg);
  if (points_)
    for (const auto& p : *points_)
      if (std::hypot(p.x, p.y) < params_.entry_keepout)
        return fmt("; lane centre %.3f m to the side, a plant %.2f m away: steering in", e.centre,
                   std::hypot(p.x, p.y));
  entry_side_ = e.centre > 0.0 ? +1 : -1;
  // Only turned: the spin that aligns the robot is all the entry needs; turning first toward
  // the entry angle would add a spin of up to twice it for nothing.
  if (!(std::abs(e.centre) > params_.entry_offset)) {
    go(FsmState::EntryBack, time,
       fmt("lane centre %.3f m to the side, rows at %.1f deg: turning along them", e.centre,
           e.angle * kDeg),
       out);
    return "";
  }
  go(FsmState::EntryTurn, time,
     fmt("lane centre %.3f m to the side, rows at %.1f deg: turning to enter it", e.centre,
         e.angle * kDeg),
     out);
  return "";
}

void StateMachine::entry_state(double time, const Selection& sel, FsmOutput& out) {
  const LaneState& e = sel.estimate;
  constexpr double kAligned = 0.03;  // rad
  if (state_ == FsmState::EntryDrive) {
    if (entry_side_ * e.centre <= 0.01 || std::abs(e.centre) <= 0.01) {
      enter_stop(FsmState::LinearStop, FsmState::EntryBack, time,
                 fmt("at the lane centre (offset %.3f m)", e.centre), out);
      return;
    }
    const int direction = -last_motion_;
    if (points_)
      if (const auto p = nearest_in_path(
              *points_, direction, path_up_to(std::abs(e.centre) / std::sin(params_.entry_angle)),
              e.angle)) {
        out.reason = fmt("a plant %.2f m away in the entry's path", *p);
        return;
      }
    out.command = hold_heading(direction * params_.mid_speed * params_.unit_speed,
                               last_motion_ * entry_side_ * params_.entry_angle, e.angle);
    return;
  }
  // Backing toward the centre, against the direction of travel: driving backward with heading
  // psi moves the robot by -sin(psi) sideways, so the rows must read motion * side * angle.
  const double target =
      state_ == FsmState::EntryTurn ? last_motion_ * entry_side_ * params_.entry_angle : 0.0;
  const double error = e.angle - target;
  if (std::abs(error) <= kAligned) {
    if (state_ == FsmState::EntryTurn)
      enter_stop(FsmState::AngularStop, FsmState::EntryDrive, time,
                 fmt("rows at %.1f deg", e.angle * kDeg), out);
    else
      enter_stop(FsmState::AngularStop, lane_following(), time,
                 fmt("aligned with the rows (%.1f deg), entering the lane", e.angle * kDeg), out);
    return;
  }
  // The rows' angle falls as the robot turns counter-clockwise.
  out.command = spin(error > 0.0 ? -1 : +1);
}

void StateMachine::merge_state(double time, const Selection& sel, FsmOutput& out) {
  const int g = turn_sign();
  const double angle = sel.estimate.angle;
  if (g * angle <= params_.turn_merge_angle) {
    ++lane_;
    // The new lane is driven the other way, and entered as the first one was: the merge leaves
    // the robot turned by up to turn_merge_angle and a few centimetres off the centre, which a
    // narrow lane's first plants do not forgive.
    last_motion_ = -last_motion_;
    entry_check_ = true;
    enter_stop(FsmState::AngularStop, lane_following(), time,
               fmt("rows at %.1f deg, lane %.0f", angle * kDeg, static_cast<double>(lane_)), out);
    return;
  }
  out.command = spin(g > 0 ? -1 : +1);
}

}  // namespace engrais::navigation
