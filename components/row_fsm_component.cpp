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
#include "engrais/composition/component.hpp"
#include "engrais/navigation/control_cycle.hpp"
#include "engrais/navigation/drive_guard.hpp"
#include "engrais/safety/watchdog.hpp"

namespace engrais::components {

using composition::Context;
using composition::Parameters;

namespace {

navigation::LaneGuidanceParams read_guidance(const Parameters& p) {
  navigation::LaneGuidanceParams g;
  g.ratio_gain = p.get<double>("ratio_gain", g.ratio_gain);
  p.check(g.ratio_gain > 0, "ratio_gain", "must be positive");

  const Parameters cl = p.child("clearance");
  auto& c = g.clearance;
  c.enabled = cl.get<bool>("enabled", c.enabled);
  c.near = cl.get<double>("near", c.near);
  c.far = cl.get<double>("far", c.far);
  c.band = cl.get<double>("band", c.band);
  c.reach_inside = cl.get<double>("reach_inside", c.reach_inside);
  cl.check(c.reach_inside >= 0, "reach_inside", "must be >= 0 (m)");
  c.wheel_outer = cl.get<double>("wheel_outer", c.wheel_outer);
  c.margin = cl.get<double>("margin", c.margin);
  c.max_shift = cl.get<double>("max_shift", c.max_shift);
  c.gain = cl.get<double>("gain", c.gain);
  cl.check(c.gain > 0 && c.gain <= 1, "gain", "must be in (0, 1]");
  return g;
}

navigation::FsmParams read_fsm(const Parameters& fsm) {
  navigation::FsmParams f;
  f.turn_times = fsm.get<int>("lanes", f.turn_times);
  fsm.check(f.turn_times >= 1, "lanes", "must be at least 1");
  f.body_length = fsm.get<double>("body_length", f.body_length);
  f.wheel_separation = fsm.get<double>("wheel_separation", f.wheel_separation);
  fsm.check(f.wheel_separation > 0, "wheel_separation", "must be positive (m)");
  f.end_of_row_margin = fsm.get<double>("end_of_row_margin", f.end_of_row_margin);
  f.end_of_row_hits = fsm.get<int>("end_of_row_hits", f.end_of_row_hits);
  f.end_of_row_band = fsm.get<double>("end_of_row_band", f.end_of_row_band);
  f.end_of_row_points = fsm.get<int>("end_of_row_points", f.end_of_row_points);
  f.turn_clearance = fsm.get<double>("turn_clearance", f.turn_clearance);
  f.turn_begin_angle = fsm.get<double>("turn_begin_angle", f.turn_begin_angle);
  f.turn_merge_angle = fsm.get<double>("turn_merge_angle", f.turn_merge_angle);
  f.mid_centre_precision = fsm.get<double>("mid_centre_precision", f.mid_centre_precision);
  f.spin_speed = fsm.get<double>("spin_speed", f.spin_speed);
  f.mid_speed = fsm.get<double>("mid_speed", f.mid_speed);
  f.unit_speed = fsm.get<double>("unit_speed", f.unit_speed);
  f.stop_dwell = fsm.get<double>("stop_dwell", f.stop_dwell);
  f.stop_timeout = fsm.get<double>("stop_timeout", f.stop_timeout);
  f.lost_timeout = fsm.get<double>("lost_timeout", f.lost_timeout);
  f.acquire_timeout = fsm.get<double>("acquire_timeout", f.acquire_timeout);
  fsm.check(f.lost_timeout > 0 && f.acquire_timeout > 0, "lost_timeout",
            "lost_timeout and acquire_timeout must be positive (s)");
  f.slow_sigma = fsm.get<double>("slow_sigma", f.slow_sigma);
  f.stop_sigma = fsm.get<double>("stop_sigma", f.stop_sigma);
  fsm.check(f.slow_sigma > 0 && f.stop_sigma > f.slow_sigma, "stop_sigma",
            "must exceed slow_sigma, both positive (m)");
  f.min_speed_factor = fsm.get<double>("min_speed_factor", f.min_speed_factor);
  fsm.check(f.min_speed_factor > 0 && f.min_speed_factor <= 1, "min_speed_factor",
            "must be in (0, 1]");
  f.blind_sigma = fsm.get<double>("blind_sigma", f.blind_sigma);
  fsm.check(f.blind_sigma >= f.stop_sigma, "blind_sigma",
            "must be at least stop_sigma (equal: never creep on an uncertain estimate)");
  f.approach_speed = fsm.get<double>("approach_speed", f.approach_speed);
  fsm.check(f.approach_speed > 0, "approach_speed", "must be positive (m/s)");
  f.approach_distance = fsm.get<double>("approach_distance", f.approach_distance);
  fsm.check(f.approach_distance >= 0, "approach_distance", "must be >= 0 (m; 0: never creep)");
  const Parameters path = fsm.child("path");
  f.path.margin = path.get<double>("margin", f.path.margin);
  path.check(f.path.margin >= 0, "margin", "must be >= 0 (m)");
  f.path.lookahead = path.get<double>("lookahead", f.path.lookahead);
  path.check(f.path.lookahead > 0, "lookahead", "must be positive (m)");
  f.lane_shift_side = fsm.get<int>("lane_shift_side", f.lane_shift_side);
  const std::string pattern = fsm.get<std::string>("pattern", "");
  if (!pattern.empty()) {
    try {
      f.pattern = navigation::parse_lane_pattern(pattern);
    } catch (const std::invalid_argument& e) {
      fsm.fail("pattern", e.what());
    }
  }
  fsm.check(f.lane_shift_side == 1 || f.lane_shift_side == -1, "lane_shift_side",
            "must be +1 or -1");
  return f;
}

// Everything that may stop or slow the FSM's command (navigation/drive_guard.hpp); each part is
// off unless the graph turns it on.
navigation::DriveGuardParams read_guard(const Parameters& p) {
  navigation::DriveGuardParams g;
  const Parameters obstacles = p.child("obstacle_stop");
  g.obstacle_stop = obstacles.get<bool>("enabled", false);
  g.gate.clear_time = obstacles.get<double>("clear_time", g.gate.clear_time);
  obstacles.check(g.gate.clear_time >= 0 && std::isfinite(g.gate.clear_time), "clear_time",
                  "must be >= 0 (seconds)");
  g.gate.confirm = obstacles.get<int>("confirm", g.gate.confirm);
  obstacles.check(g.gate.confirm >= 1, "confirm", "must be >= 1 (checks)");
  const Parameters loss = p.child("lidar_loss");
  g.lidar_timeout = loss.get<double>("timeout", 0.0);
  loss.check(g.lidar_timeout >= 0 && std::isfinite(g.lidar_timeout), "timeout",
             "must be >= 0 (seconds; 0 disables the watch)");
  g.single_lidar_speed = loss.get<double>("speed", g.single_lidar_speed);
  loss.check(g.single_lidar_speed > 0 && g.single_lidar_speed <= 1, "speed", "must be in (0, 1]");
  g.battery_min_percent = p.get<double>("battery_min_percent", 0.0);
  p.check(g.battery_min_percent >= 0 && g.battery_min_percent < 100, "battery_min_percent",
          "must be in [0, 100) (0 disables the check)");
  return g;
}

}  // namespace

class RowFsmComponent final : public composition::Component {
 public:
  explicit RowFsmComponent(Context& context)
      : context_(context),
        command_publisher_(context.publisher<engrais_msgs::msg::WheelCommand>("wheel_command")),
        state_publisher_(context.publisher<engrais_msgs::msg::NavState>("state")),
        inputs_publisher_(context.publisher<engrais_msgs::msg::ControlInputs>("control_inputs")) {
    const Parameters& p = context.parameters();
    navigation::ControlCycleParams params;
    params.guidance = read_guidance(p);
    params.fsm = read_fsm(p.child("fsm"));
    // One robot: the wheels' outer edges the guidance keeps clear of the rows are the ones the
    // FSM keeps clear of plants while creeping.
    params.fsm.path.wheel_outer = params.guidance.clearance.wheel_outer;
    silence_timeout_ = p.get<double>("lidar_silence_timeout", 0.5);
    p.check(silence_timeout_ > 0, "lidar_silence_timeout", "must be positive (seconds)");
    resume_after_ = p.get<double>("operator_resume_after", 0.0);
    p.check(
        resume_after_ == 0 || (resume_after_ > silence_timeout_ && std::isfinite(resume_after_)),
        "operator_resume_after",
        "must be 0 (every silence ends by itself) or longer than lidar_silence_timeout (s)");
    frame_id_ = p.get<std::string>("frame_id", "base_link");
    cycle_params_ = params;
    try {
      cycle_ = std::make_unique<navigation::ControlCycle>(params);
    } catch (const std::invalid_argument& e) {
      p.fail("fsm", e.what());
    }
    if (resume_after_ > 0) {
      context.subscribe<engrais_msgs::msg::DriveMode>(
          "resume", [this](const std::shared_ptr<const engrais_msgs::msg::DriveMode>& m) {
            if (m->mode() != msgs::kDriveModeAutomatic || !awaiting_operator_) return;
            awaiting_operator_ = false;
            context_.logger().info("resumed by the operator");
          });
    }
    const navigation::DriveGuardParams guard = read_guard(p);
    guard_ = std::make_unique<navigation::DriveGuard>(guard);
    subscribe_guards(p, guard);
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
    const bool use_status = p.get<bool>("use_wheel_status", false);
    if (use_status || guard.battery_min_percent > 0) {
      status_max_age_ = p.get<double>("wheel_status_max_age", 0.5);
      p.check(status_max_age_ > 0, "wheel_status_max_age", "must be positive (seconds)");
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

  void subscribe_guards(const Parameters& p, const navigation::DriveGuardParams& guard) {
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
    if (p.get<bool>("use_heartbeat", false)) {
      const double timeout = p.get<double>("heartbeat_timeout", 0.5);
      p.check(timeout > 0 && std::isfinite(timeout), "heartbeat_timeout",
              "must be positive (seconds)");
      watchdog_.emplace(composition::from_seconds(timeout));
      context_.subscribe<engrais_msgs::msg::Heartbeat>(
          "heartbeat", [this](const std::shared_ptr<const engrais_msgs::msg::Heartbeat>& m) {
            watchdog_->on_heartbeat(context_.now(), m->sender(), m->emergency());
          });
    }
    // Manual mode pauses navigation; automatic mode again starts it afresh, and an automatic
    // command in End or Lost is the operator's way to start a new mission.
    if (p.get<bool>("use_mode", false)) {
      const std::string initial = p.get<std::string>("initial_mode", "manual");
      p.check(initial == "manual" || initial == "automatic", "initial_mode",
              "must be manual or automatic, got '" + initial + "'");
      automatic_ = initial == "automatic";
      context_.subscribe<engrais_msgs::msg::DriveMode>(
          "mode", [this](const std::shared_ptr<const engrais_msgs::msg::DriveMode>& m) {
            on_mode(m->mode() == msgs::kDriveModeAutomatic);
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
    nav.level = state_name_ == "Lost" ? msgs::kDiagnosticError
                : !held_.empty()      ? msgs::kDiagnosticWarn
                                      : msgs::kDiagnosticOk;
    nav.message = state_name_ + (last_reason_.empty() ? "" : ": " + last_reason_);
    nav.add("state", state_name_)
        .add("held", held_)
        .add("automatic", automatic_ ? "true" : "false");
    out.push_back(std::move(nav));
    Diagnostic lidars;
    lidars.name = context_.name() + ": lidars";
    const auto lost = guard_->lost_lidar(now_s());
    if (lidar_silence_ > silence_timeout_) {
      lidars.level = msgs::kDiagnosticError;
      lidars.message = "no line set for " + std::to_string(lidar_silence_) + " s";
    } else if (lost) {
      lidars.level = msgs::kDiagnosticWarn;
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
      battery.level = held_.rfind("battery", 0) == 0 ? msgs::kDiagnosticError : msgs::kDiagnosticOk;
      battery.message = std::to_string(low) + " %";
      battery.add("left_percent", std::to_string(battery_[0]))
          .add("right_percent", std::to_string(battery_[1]));
      out.push_back(std::move(battery));
    }
    if (watchdog_) {
      Diagnostic beat;
      beat.name = context_.name() + ": heartbeat";
      const std::string why = watchdog_->reason(context_.now());
      beat.level = why.empty() ? msgs::kDiagnosticOk : msgs::kDiagnosticError;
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
      hold("row selection with unknown status '" + message.status() + "'");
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
    const std::string state = navigation::to_string(cycle_->fsm().state());
    if (state == "Initial" || state == "End" || state == "Lost") return false;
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
    state_name_ = state_name;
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
    state.state(state_name);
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
  std::string state_name_ = "Initial";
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

ENGRAIS_REGISTER_COMPONENT(engrais::components::RowFsmComponent, "engrais::RowFsm",
                           "row selection + lane controller answer -> wheel command, nav state: "
                           "lane guidance and the row-end state machine")
