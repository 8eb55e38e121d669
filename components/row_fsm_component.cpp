// engrais::RowFsm: the row-end state machine and its lane guidance (the selection's lane
// estimate, wheel clearance, ratio gain). Each row selection opens a control period; while
// following a lane the FSM asks the lane controller (engrais::FuzzyController) for the wheels and
// finishes the period on its answer, otherwise at once. Publishes the wheel command and the
// navigation state.
//
// On one host the request and the answer are delivered at the period's own time, so the loop
// closes within the period; across hosts the wheel command leaves one round trip later. An
// answer that has not come by the next selection is taken as no output (the robot holds still).
//
// While the line sets are silent (a lidar pipeline down, or central's link to the boards out) the
// state machine is not stepped: the wheels are stopped and the FSM resumes where it was once line
// sets come again, rather than running its timeouts and turns on rows it cannot see. A silence
// longer than operator_resume_after leaves the robot stopped until the operator resumes it (an
// automatic-mode DriveMode on the resume port): the field may have changed meanwhile.
#include <cmath>

#include "engrais/components/diagnostics.hpp"
#include "engrais/components/navigation_conversions.hpp"
#include "engrais/components/parameter_schema.hpp"
#include "engrais/components/type_names.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/parameter_table.hpp"
#include "engrais/composition/robot_values.hpp"
#include "engrais/msgs/builtin_interfaces.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/navigation/control_cycle.hpp"
#include "engrais/navigation/drive_guard.hpp"
#include "engrais/safety/watchdog.hpp"

namespace engrais::components {

using composition::Context;
using composition::Parameters;

namespace {

using composition::ParameterDoc;
using composition::ParameterTable;
using composition::Range;

ParameterTable<navigation::ClearanceParams> clearance_table() {
  using C = navigation::ClearanceParams;
  ParameterTable<C> t;
  t.flag("enabled", &C::enabled, "shift the lane target away from plants near a wheel");
  t.number("near", &C::near, Range::any(), "m", "plants from this far ahead of the robot centre");
  t.number("far", &C::far, Range::any(), "m", "to this far");
  t.number("band", &C::band, Range::at_least(0), "m",
           "half-width around a lane row that counts as that row");
  t.number("reach_inside", &C::reach_inside, Range::at_least(0), "m",
           "a plant counts as its side's up to this far inside a centred wheel's outer edge");
  t.number("wheel_outer", &C::wheel_outer, Range::above(0), "m",
           "the wheels' outer edges from the centre line (also the FSM's path.wheel_outer)");
  t.number("margin", &C::margin, Range::at_least(0), "m",
           "wanted between a wheel's outer edge and a plant centre");
  t.number("max_shift", &C::max_shift, Range::at_least(0), "m", "largest shift of the target");
  t.number("gain", &C::gain, Range::open_closed(0, 1), "",
           "low-pass weight of a new shift per period");
  return t;
}

ParameterTable<navigation::PathClearance> path_table() {
  using P = navigation::PathClearance;
  ParameterTable<P> t;
  // wheel_outer is clearance.wheel_outer: one robot.
  t.number("margin", &P::margin, Range::at_least(0), "m",
           "kept beyond the wheels' outer edges while creeping");
  t.number("lookahead", &P::lookahead, Range::above(0), "m", "the path checked ahead");
  t.number("min_row_gap", &P::min_row_gap, Range::at_least(0), "m",
           "a plant with a neighbour between min_row_gap and row_gap along row_angle is a row's");
  t.number("row_gap", &P::row_gap, Range::above(0), "m", "see min_row_gap");
  t.number("row_angle", &P::row_angle, Range::at_least(0), "rad", "see min_row_gap");
  t.integer<std::size_t>("min_row_plants", &P::min_row_plants, Range::any(), "plants",
                         "and at least this many on its line along the rows (approach)");
  t.number("row_share", &P::row_share, Range::closed(0, 1), "",
           "and at least this share of the best-filled line's objects");
  t.number("row_band", &P::row_band, Range::at_least(0), "m",
           "half width of a line along the rows");
  return t;
}

ParameterTable<navigation::RowDirectionParams> row_direction_table() {
  using R = navigation::RowDirectionParams;
  ParameterTable<R> t;
  t.number("max_angle", &R::max_angle, Range::above(0), "rad",
           "directions tried from the robot's heading");
  t.number("step", &R::step, Range::above(0), "rad", "between the directions tried");
  t.number("band", &R::band, Range::above(0), "m", "width of the bands across a direction");
  t.number("object_cell", &R::object_cell, Range::at_least(0), "m",
           "returns in one cell of this grid count as one object (0: each return counts)");
  t.integer<std::size_t>("min_points", &R::min_points, Range::any(), "points",
                         "fewer points show no direction");
  t.number("min_contrast", &R::min_contrast, Range::at_least(0), "",
           "the best direction's concentration over the median");
  return t;
}

ParameterTable<navigation::FsmParams> fsm_table() {
  using F = navigation::FsmParams;
  ParameterTable<F> t;
  t.integer<int>("lanes", &F::turn_times, Range::at_least(1), "lanes", "lanes to drive");
  t.number("body_length", &F::body_length, Range::above(0), "m", "the robot's length");
  t.number("wheel_separation", &F::wheel_separation, Range::above(0), "m",
           "for the yaw rate of measured wheel speeds");
  t.number("end_of_row_margin", &F::end_of_row_margin, Range::any(), "m",
           "a lane ends when every row ends this much plus body_length / 2 behind the centre");
  t.integer<int>("end_of_row_hits", &F::end_of_row_hits, Range::at_least(1), "periods", "in a row");
  t.number("end_of_row_band", &F::end_of_row_band, Range::at_least(0), "m",
           "plants within this of a row still ahead hold the robot in the lane");
  t.integer<int>("end_of_row_points", &F::end_of_row_points, Range::any(), "plants",
                 "that many of them");
  t.number("turn_clearance", &F::turn_clearance, Range::at_least(0), "m",
           "the robot centre stays this far beyond the row ends through a turn (0: off)");
  t.number("turn_begin_angle", &F::turn_begin_angle, Range::above(0), "rad",
           "heading of the turns' diagonal");
  t.number("turn_merge_angle", &F::turn_merge_angle, Range::at_least(0), "rad",
           "the merge spin ends within this (less than turn_begin_angle)");
  t.number("mid_centre_precision", &F::mid_centre_precision, Range::above(0), "m",
           "the diagonal ends this close to the target lane's centre");
  t.number("spin_speed", &F::spin_speed, Range::any(), "units", "spins (units of unit_speed)");
  t.number("mid_speed", &F::mid_speed, Range::any(), "units", "the diagonal (units of unit_speed)");
  t.number("heading_gain", &F::heading_gain, Range::at_least(0), "1/s",
           "diagonal drives hold their heading: yaw rate = gain * heading error");
  t.number("max_heading_rate", &F::max_heading_rate, Range::at_least(0), "rad/s",
           "at most this yaw rate");
  t.number("overrun_factor", &F::overrun_factor, Range::at_least(1), "",
           "a diagonal this many times its plan (plus a body length) stops");
  t.number("stop_counter_speed", &F::stop_counter_speed, Range::any(), "units",
           "counter-command of the stop states (only with measured wheel speeds)");
  t.number("unit_speed", &F::unit_speed, Range::above(0), "m/s", "one original command unit");
  t.number("stop_linear_speed", &F::stop_linear_speed, Range::at_least(0), "m/s",
           "stopped below this speed for stop_dwell");
  t.number("stop_angular_speed", &F::stop_angular_speed, Range::at_least(0), "rad/s",
           "and below this yaw rate");
  t.number("stop_dwell", &F::stop_dwell, Range::above(0), "s", "for this long");
  t.number("stop_timeout", &F::stop_timeout, Range::above(0), "s",
           "after this long of zero command the robot is taken as stopped (>= stop_dwell)");
  t.number("slow_sigma", &F::slow_sigma, Range::above(0), "m",
           "above this lane-centre uncertainty the speed falls");
  t.number("stop_sigma", &F::stop_sigma, Range::above(0), "m",
           "above this the robot holds still (more than slow_sigma)");
  t.number("min_speed_factor", &F::min_speed_factor, Range::open_closed(0, 1), "",
           "speed factor at stop_sigma");
  t.number("lost_timeout", &F::lost_timeout, Range::above(0), "s",
           "held still this long without an estimate: Lost");
  t.number("blind_sigma", &F::blind_sigma, Range::above(0), "m",
           "up to this uncertainty a clear path is crept along (at least stop_sigma)");
  t.block<navigation::PathClearance>("path", &F::path, path_table(),
                                     "the path a creeping robot keeps clear");
  t.number("approach_speed", &F::approach_speed, Range::above(0), "m/s",
           "creeping towards the rows before a lane is found");
  t.number("approach_distance", &F::approach_distance, Range::at_least(0), "m",
           "at most this far (0: off)");
  t.block<navigation::RowDirectionParams>("row_direction", &F::row_direction, row_direction_table(),
                                          "the rows' direction from the plants in view (approach)");
  t.number("row_direction_memory", &F::row_direction_memory, Range::at_least(0), "s",
           "the plants seen this long count for the rows' direction (0: this period's)");
  t.number("acquire_timeout", &F::acquire_timeout, Range::above(0), "s",
           "waiting this long for a lane is reported");
  t.number("entry_offset", &F::entry_offset, Range::at_least(0), "m",
           "entering a lane farther than this off its centre: spin, back away, spin back");
  t.number("entry_heading", &F::entry_heading, Range::at_least(0), "rad",
           "or turned more than this from the rows");
  t.number("entry_angle", &F::entry_angle, Range::at_least(0), "rad", "heading of that manoeuvre");
  t.number("entry_keepout", &F::entry_keepout, Range::at_least(0), "m",
           "only with no plant this close to the robot centre");
  t.integer<int>("lane_shift_side", &F::lane_shift_side, Range::any(), "",
                 "+1: the next lane is to the left (+y), -1: to the right");
  t.rule(
      "lane_shift_side", [](const F& f) { return f.lane_shift_side * f.lane_shift_side == 1; },
      "must be +1 or -1");
  t.custom("pattern",
           [](const Parameters& p, F& f) {
             const std::string pattern = p.get<std::string>("pattern", "");
             if (pattern.empty()) return;
             try {
               f.pattern = navigation::parse_lane_pattern(pattern);
             } catch (const std::invalid_argument& e) {
               p.fail("pattern", e.what());
             }
           },
           {"pattern", "string", "(none)", "", "",
            "lane pattern, e.g. S-2L-1R-F: replaces lanes and lane_shift_side"});
  t.rule(
      "lost_timeout", [](const F& f) { return f.lost_timeout > 0 && f.acquire_timeout > 0; },
      "lost_timeout and acquire_timeout must be positive (s)");
  t.rule(
      "stop_sigma", [](const F& f) { return f.stop_sigma > f.slow_sigma; },
      "must exceed slow_sigma");
  t.rule(
      "blind_sigma", [](const F& f) { return f.blind_sigma >= f.stop_sigma; },
      "must be at least stop_sigma (equal: never creep on an uncertain estimate)");
  t.rule(
      "turn_merge_angle", [](const F& f) { return f.turn_merge_angle < f.turn_begin_angle; },
      "must be less than turn_begin_angle");
  t.rule(
      "stop_timeout", [](const F& f) { return f.stop_timeout >= f.stop_dwell; },
      "must be at least stop_dwell");
  return t;
}

// Everything that may stop or slow the FSM's command (navigation/drive_guard.hpp); each part is
// off unless the graph turns it on.
ParameterTable<navigation::DriveGuardParams> obstacle_stop_table() {
  using G = navigation::DriveGuardParams;
  ParameterTable<G> t;
  t.flag("enabled", &G::obstacle_stop, "hold the robot for what the corridor checks report");
  t.number(
      "clear_time", [](G& g) -> double& { return g.gate.clear_time; }, Range::at_least(0), "s",
      "the corridor must stay clear this long before the robot moves on");
  t.integer<int>(
      "confirm", [](G& g) -> int& { return g.gate.confirm; }, Range::at_least(1), "checks",
      "consecutive checks that must see a thing");
  return t;
}

ParameterTable<navigation::DriveGuardParams> lidar_loss_table() {
  using G = navigation::DriveGuardParams;
  ParameterTable<G> t;
  t.number("timeout", &G::lidar_timeout, Range::at_least(0), "s",
           "one lidar's line sets silent this long: go on with the other (0: off)");
  t.number("speed", &G::single_lidar_speed, Range::open_closed(0, 1), "",
           "share of the command with one lidar");
  return t;
}

struct FsmSettings {
  navigation::ControlCycleParams cycle;
  navigation::DriveGuardParams guard;
  double silence_timeout = 0.5;
  double resume_after = 0.0;
  std::string frame_id = "base_link";
  bool use_wheel_status = false;
  double wheel_status_max_age = 0.5;
  bool use_heartbeat = false;
  double heartbeat_timeout = 0.5;
  bool use_mode = false;
  std::string initial_mode = "manual";
};

const ParameterTable<FsmSettings>& table() {
  static const ParameterTable<FsmSettings> t = [] {
    using S = FsmSettings;
    using navigation::LaneGuidanceParams;
    ParameterTable<S> t;
    t.number(
        "ratio_gain", [](S& s) -> double& { return s.cycle.guidance.ratio_gain; }, Range::above(0),
        "", "lane ratio gain before the fuzzy controller (saturated)");
    t.block<navigation::ClearanceParams>(
        "clearance",
        [](S& s) -> navigation::ClearanceParams& { return s.cycle.guidance.clearance; },
        clearance_table(), "wheel clearance: the lane target shifted away from plants");
    t.block<navigation::FsmParams>(
        "fsm", [](S& s) -> navigation::FsmParams& { return s.cycle.fsm; }, fsm_table(),
        "the row-end state machine");
    t.number("lidar_silence_timeout", &S::silence_timeout, Range::above(0), "s",
             "line sets silent this long stop the wheels and pause the state machine");
    t.number("operator_resume_after", &S::resume_after, Range::at_least(0), "s",
             "a longer silence waits for the operator's automatic mode (0: never)");
    t.rule(
        "operator_resume_after",
        [](const S& s) { return s.resume_after == 0 || s.resume_after > s.silence_timeout; },
        "must be 0 (every silence ends by itself) or longer than lidar_silence_timeout (s)");
    t.text("frame_id", &S::frame_id, "frame of the published command and state");
    t.block<navigation::DriveGuardParams>("obstacle_stop", &S::guard, obstacle_stop_table(),
                                          "stop for an obstacle in the direction of travel");
    t.block<navigation::DriveGuardParams>("lidar_loss", &S::guard, lidar_loss_table(),
                                          "going on with one lidar");
    t.number(
        "battery_min_percent", [](S& s) -> double& { return s.guard.battery_min_percent; },
        Range::closed_open(0, 100), "%", "below this charge (either wheel) stop (0: off)");
    t.flag("use_wheel_status", &S::use_wheel_status,
           "the stop states end on the wheels' measured speeds");
    t.number("wheel_status_max_age", &S::wheel_status_max_age, Range::above(0), "s",
             "an older wheel status is not used");
    t.flag("use_heartbeat", &S::use_heartbeat,
           "the e-stop and heartbeat stop navigation's output too");
    t.number("heartbeat_timeout", &S::heartbeat_timeout, Range::above(0), "s",
             "with use_heartbeat: a heartbeat silent this long stops");
    t.flag("use_mode", &S::use_mode, "manual mode pauses navigation (the mode input)");
    t.choice<std::string>("initial_mode", &S::initial_mode,
                          {{"manual", "manual"}, {"automatic", "automatic"}},
                          "with use_mode: the mode before the first DriveMode");
    return t;
  }();
  return t;
}

}  // namespace

class RowFsmComponent final : public composition::Component {
 public:
  explicit RowFsmComponent(Context& context)
      : context_(context),
        command_publisher_(context.publisher<engrais_msgs::msg::WheelCommand>("wheel_command")),
        state_publisher_(context.publisher<engrais_msgs::msg::NavState>("state")),
        inputs_publisher_(context.publisher<engrais_msgs::msg::ControlInputs>("control_inputs")) {
    const FsmSettings settings = table().read(context.parameters());
    navigation::ControlCycleParams params = settings.cycle;
    // One robot: the wheels' outer edges the guidance keeps clear of the rows are the ones the
    // FSM keeps clear of plants while creeping.
    params.fsm.path.wheel_outer = params.guidance.clearance.wheel_outer;
    silence_timeout_ = settings.silence_timeout;
    resume_after_ = settings.resume_after;
    frame_id_ = settings.frame_id;
    cycle_params_ = params;
    try {
      cycle_ = std::make_unique<navigation::ControlCycle>(params);
    } catch (const std::invalid_argument& e) {
      context.parameters().fail("fsm", e.what());
    }
    if (resume_after_ > 0) {
      context.subscribe<engrais_msgs::msg::DriveMode>(
          "resume", [this](const std::shared_ptr<const engrais_msgs::msg::DriveMode>& m) {
            if (m->mode() != engrais_msgs::msg::DriveMode_Constants::AUTOMATIC ||
                !awaiting_operator_)
              return;
            awaiting_operator_ = false;
            context_.logger().info("resumed by the operator");
          });
    }
    const navigation::DriveGuardParams& guard = settings.guard;
    guard_ = std::make_unique<navigation::DriveGuard>(guard);
    subscribe_guards(settings);
    report_diagnostics(context, [this] { return diagnostics(); });
    context.subscribe<engrais_msgs::msg::RowSelection>(
        "selection", [this](const std::shared_ptr<const engrais_msgs::msg::RowSelection>& m) {
          on_selection(*m);
        });
    context.subscribe<engrais_msgs::msg::WheelCommand>(
        "lane_command", [this](const std::shared_ptr<const engrais_msgs::msg::WheelCommand>& m) {
          on_lane_command(*m);
        });
    // Measured wheel speeds let the stop states end on the wheels rather than on the rows'
    // apparent motion; optional, so a graph without odometry keeps the rows-only test.
    // The battery check reads the same status messages.
    const bool use_status = settings.use_wheel_status;
    if (use_status || guard.battery_min_percent > 0) {
      status_max_age_ = settings.wheel_status_max_age;
      context.subscribe<engrais_msgs::msg::WheelStatus>(
          "left_status",
          [this, use_status](const std::shared_ptr<const engrais_msgs::msg::WheelStatus>& m) {
            if (use_status) left_ = {context_.now(), m->speed()};
            guard_->battery(now_s(), "left", m->battery_percent());
            battery_[0] = m->battery_percent();
          });
      context.subscribe<engrais_msgs::msg::WheelStatus>(
          "right_status",
          [this, use_status](const std::shared_ptr<const engrais_msgs::msg::WheelStatus>& m) {
            if (use_status) right_ = {context_.now(), m->speed()};
            guard_->battery(now_s(), "right", m->battery_percent());
            battery_[1] = m->battery_percent();
          });
    }
  }

 private:
  double now_s() const { return composition::to_seconds(context_.now()); }

  void subscribe_guards(const FsmSettings& settings) {
    const navigation::DriveGuardParams& guard = settings.guard;
    if (guard.obstacle_stop) {
      context_.subscribe<engrais_msgs::msg::CorridorCheck>(
          "corridor", [this](const std::shared_ptr<const engrais_msgs::msg::CorridorCheck>& m) {
            obstacle::CorridorReport r;
            r.blocked = m->blocked();
            r.what = m->what();
            r.distance = m->distance();
            r.width = m->width();
            r.lateral = m->lateral();
            r.blobs = m->blobs();
            guard_->corridor(now_s(), m->direction() > 0 ? +1 : -1, r);
          });
    }
    if (guard.lidar_timeout > 0) {
      context_.subscribe<engrais_msgs::msg::LineSet>(
          "front_lines", [this](const std::shared_ptr<const engrais_msgs::msg::LineSet>&) {
            guard_->lines(now_s(), navigation::LidarId::Front);
          });
      context_.subscribe<engrais_msgs::msg::LineSet>(
          "back_lines", [this](const std::shared_ptr<const engrais_msgs::msg::LineSet>&) {
            guard_->lines(now_s(), navigation::LidarId::Back);
          });
    }
    // The e-stop and heartbeat stop navigation's own output too, not only the motor bridges.
    if (settings.use_heartbeat) {
      watchdog_.emplace(composition::from_seconds(settings.heartbeat_timeout));
      context_.subscribe<engrais_msgs::msg::Heartbeat>(
          "heartbeat", [this](const std::shared_ptr<const engrais_msgs::msg::Heartbeat>& m) {
            watchdog_->on_heartbeat(context_.now(), m->sender(), m->emergency());
          });
    }
    // Manual mode pauses navigation; automatic mode again starts it afresh, and an automatic
    // command in End or Lost is the operator's way to start a new mission.
    if (settings.use_mode) {
      automatic_ = settings.initial_mode == "automatic";
      context_.subscribe<engrais_msgs::msg::DriveMode>(
          "mode", [this](const std::shared_ptr<const engrais_msgs::msg::DriveMode>& m) {
            on_mode(m->mode() == engrais_msgs::msg::DriveMode_Constants::AUTOMATIC);
          });
    }
  }

  void on_mode(bool automatic) {
    const auto state = cycle_->fsm().state();
    const bool finished = state == navigation::FsmState::End || state == navigation::FsmState::Lost;
    if (automatic && (!automatic_ || finished)) {
      // A period under way belongs to the mission that ends here.
      cycle_ = std::make_unique<navigation::ControlCycle>(cycle_params_);
      context_.logger().info() << "automatic mode: navigation re-initialised"
                               << (finished
                                       ? std::string(" (was ") + navigation::to_string(state) + ")"
                                       : std::string());
    } else if (!automatic && automatic_) {
      context_.logger().info("manual mode: navigation paused");
    }
    automatic_ = automatic;
  }

  // Why navigation must not drive now, from the stops outside the FSM; empty when none.
  std::string imposed_stop() const {
    if (watchdog_) {
      const std::string why = watchdog_->cause(context_.now());
      if (!why.empty()) return why;
    }
    if (!automatic_) return "manual mode";
    return "";
  }

  std::vector<Diagnostic> diagnostics() const {
    std::vector<Diagnostic> out;
    Diagnostic nav;
    nav.name = context_.name() + ": navigation";
    const std::string state_name = navigation::to_string(state_);
    nav.level = state_ == navigation::FsmState::Lost ? diagnostic_level::ERROR
                : !held_.empty()                     ? diagnostic_level::WARN
                                                     : diagnostic_level::OK;
    nav.message = state_name + (last_reason_.empty() ? "" : ": " + last_reason_);
    nav.add("state", state_name).add("held", held_).add("automatic", automatic_ ? "true" : "false");
    out.push_back(std::move(nav));
    Diagnostic lidars;
    lidars.name = context_.name() + ": lidars";
    const auto lost = guard_->lost_lidar(now_s());
    if (lidar_silence_ > silence_timeout_) {
      lidars.level = diagnostic_level::ERROR;
      lidars.message = "no line set for " + std::to_string(lidar_silence_) + " s";
    } else if (lost) {
      lidars.level = diagnostic_level::WARN;
      lidars.message = std::string(*lost == navigation::LidarId::Front ? "front" : "back") +
                       " lidar lost: driving on the other at reduced speed";
    } else {
      lidars.message = "line sets from both";
    }
    lidars.add("silence_s", std::to_string(lidar_silence_));
    out.push_back(std::move(lidars));
    if (!std::isnan(battery_[0]) || !std::isnan(battery_[1])) {
      Diagnostic battery;
      battery.name = context_.name() + ": battery";
      const double low = std::fmin(battery_[0], battery_[1]);
      battery.level =
          held_.rfind("battery", 0) == 0 ? diagnostic_level::ERROR : diagnostic_level::OK;
      battery.message = std::to_string(low) + " %";
      battery.add("left_percent", std::to_string(battery_[0]))
          .add("right_percent", std::to_string(battery_[1]));
      out.push_back(std::move(battery));
    }
    if (watchdog_) {
      Diagnostic beat;
      beat.name = context_.name() + ": heartbeat";
      const std::string why = watchdog_->reason(context_.now());
      beat.level = why.empty() ? diagnostic_level::OK : diagnostic_level::ERROR;
      beat.message = why.empty() ? "fresh" : why;
      out.push_back(std::move(beat));
    }
    return out;
  }

  struct WheelReading {
    composition::Time at{};
    double speed = 0.0;
  };

  void on_selection(const engrais_msgs::msg::RowSelection& message) {
    if (cycle_->pending()) {
      context_.logger().warn("no answer from the lane controller within a period; holding still");
      finish(std::nullopt);
    }
    const auto selection = to_selection(message);
    if (!selection) {
      hold("row selection with unknown status " + std::to_string(message.status()));
      return;
    }
    lidar_silence_ = message.lidar_silence();
    if (held_for_silence()) return;
    stamp_ = message.header().stamp();
    const auto ask = cycle_->begin(composition::to_seconds(composition::from_stamp(stamp_)),
                                   *selection, to_points(message.points()));
    row_spacing_ = selection->row_spacing;
    selected_ = message.lines();
    if (!ask) {
      finish(std::nullopt);
      return;
    }
    engrais_msgs::msg::ControlInputs request;
    request.header(message.header());
    request.ratio(ask->ratio);
    request.angle(ask->angle);
    inputs_publisher_.publish(std::move(request));
  }

  // Stops the wheels without stepping the FSM while the line sets are silent and, after a long
  // silence, until the operator resumes; false when the FSM may go on.
  bool held_for_silence() {
    using navigation::FsmState;
    const FsmState state = cycle_->fsm().state();
    if (state == FsmState::Initial || state == FsmState::End || state == FsmState::Lost)
      return false;
    if (lidar_silence_ > silence_timeout_) {
      if (resume_after_ > 0 && lidar_silence_ > resume_after_ && !awaiting_operator_) {
        awaiting_operator_ = true;
        context_.logger().warn() << "no line set for " << lidar_silence_ << " s (over "
                                 << resume_after_ << " s): stopped until the operator resumes";
      }
      const std::string why =
          "lidar silence: no line set for " + std::to_string(lidar_silence_) + " s; wheels stopped";
      if (!silence_reported_) context_.logger().warn(why);
      silence_reported_ = true;
      hold(why + (awaiting_operator_ ? std::string(", then waiting for the operator to resume")
                                     : std::string(", resuming when line sets return")));
      return true;
    }
    if (silence_reported_) context_.logger().info("line sets again");
    silence_reported_ = false;
    if (awaiting_operator_) {
      hold("stopped after a lidar silence of over " + std::to_string(resume_after_) +
           " s: waiting for the operator to resume (automatic mode)");
      return true;
    }
    return false;
  }

  void on_lane_command(const engrais_msgs::msg::WheelCommand& answer) {
    if (!cycle_->pending() ||
        composition::from_stamp(answer.header().stamp()) != composition::from_stamp(stamp_)) {
      context_.logger().debug("lane controller answer for another period dropped");
      return;
    }
    finish(navigation::WheelCommand{answer.left(), answer.right()});
  }

  std::optional<navigation::WheelSpeeds> measured() const {
    const composition::Time now = context_.now();
    const composition::Duration max_age = composition::from_seconds(status_max_age_);
    if (!left_ || !right_ || now - left_->at > max_age || now - right_->at > max_age)
      return std::nullopt;
    return navigation::WheelSpeeds{left_->speed, right_->speed};
  }

  void finish(const std::optional<navigation::WheelCommand>& answer) {
    navigation::FsmOutput out = cycle_->finish(answer, measured());
    publish(out);
  }

  // Zero command without stepping the FSM.
  void hold(const std::string& why) {
    navigation::FsmOutput out;
    out.state = cycle_->fsm().state();
    out.lane = cycle_->fsm().lane();
    out.reason = "holding still: " + why;
    publish(out);
  }

  void publish(navigation::FsmOutput& out) {
    const composition::Time now = context_.now();
    const std::string state_name = navigation::to_string(out.state);
    std::string reason = out.reason;
    if (!std::isfinite(out.command.left) || !std::isfinite(out.command.right)) {
      reason = "non-finite wheel command replaced by a stop";
      context_.logger().error(reason);
      out.command = {};
    }
    const navigation::GuardVerdict verdict = guard_->apply(now_s(), out.command, imposed_stop());
    held_ = verdict.reason;
    state_ = out.state;
    out.command = verdict.command;
    if (!verdict.reason.empty()) reason = verdict.reason;
    // The state topic keeps the last reason: say that the stop is over.
    if (verdict.reason.empty() && reason.empty() && !verdict.notices.empty())
      reason = verdict.notices.back();
    for (const auto& w : verdict.warnings) context_.logger().warn(w);
    for (const auto& n : verdict.notices) context_.logger().info(n);
    if (out.transitioned) context_.logger().info() << "-> " << state_name << ": " << out.reason;
    if (!out.warning.empty()) context_.logger().warn(out.warning);

    engrais_msgs::msg::WheelCommand command;
    command.header(make_header(now, frame_id_));
    command.left(out.command.left);
    command.right(out.command.right);
    command_publisher_.publish(std::move(command));

    engrais_msgs::msg::NavState state;
    state.header(make_header(now, frame_id_));
    state.state(to_message(out.state));
    state.lane_index(static_cast<std::uint32_t>(out.lane));
    state.ratio(out.inputs ? out.inputs->ratio : std::nan(""));
    state.angle(out.inputs ? out.inputs->angle : std::nan(""));
    state.row_spacing(row_spacing_);
    if (!reason.empty()) last_reason_ = reason;
    state.reason(last_reason_);
    for (const auto& slot : selected_) state.selected().push_back(slot.line());
    state_publisher_.publish(std::move(state));
  }

  Context& context_;
  composition::Publisher<engrais_msgs::msg::WheelCommand> command_publisher_;
  composition::Publisher<engrais_msgs::msg::NavState> state_publisher_;
  composition::Publisher<engrais_msgs::msg::ControlInputs> inputs_publisher_;
  std::unique_ptr<navigation::ControlCycle> cycle_;
  navigation::ControlCycleParams cycle_params_;
  std::unique_ptr<navigation::DriveGuard> guard_;
  std::optional<safety::HeartbeatWatchdog> watchdog_;
  bool automatic_ = true;  // without a mode topic navigation always drives
  std::string held_;       // what the guard held the robot for in the last period
  navigation::FsmState state_ = navigation::FsmState::Initial;
  double battery_[2] = {std::nan(""), std::nan("")};
  // The period being closed: its stamp pairs the controller's answer with it.
  builtin_interfaces::msg::Time stamp_;
  double lidar_silence_ = 0.0;
  double row_spacing_ = 0.0;
  std::vector<engrais_msgs::msg::SelectedLine> selected_;
  std::optional<WheelReading> left_, right_;
  double status_max_age_ = 0.5;
  double silence_timeout_ = 0.5;
  double resume_after_ = 0.0;
  bool silence_reported_ = false;
  bool awaiting_operator_ = false;
  std::string frame_id_;
  std::string last_reason_;
};

}  // namespace engrais::components

ENGRAIS_REGISTER_COMPONENT(engrais::components::RowFsmComponent,
                           engrais::components::type_names::kRowFsm,
                           "row selection + lane controller answer -> wheel command, nav state: "
                           "lane guidance and the row-end state machine")
ENGRAIS_REGISTER_PARAMETER_TABLE(engrais::components::type_names::kRowFsm,
                                 engrais::components::table,
                                 engrais::components::diagnostics_docs())
// The row-end test's body length is the robot's.
ENGRAIS_REGISTER_ROBOT_VALUES(engrais::components::type_names::kRowFsm,
                              std::vector<engrais::composition::RobotValue>{
                                  {"body.length", "fsm.body_length"}})
