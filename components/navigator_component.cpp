// engrais::Navigator: the chapter-3 pipeline on one control period (seed 5.1): the line sets of
// both lidars are fused in the robot frame over each 250 ms window, then row selection and
// prediction, the fuzzy controller and the row-end state machine give the wheel command.
#include <cmath>

#include "engrais/components/conversions.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/navigation/navigator.hpp"

namespace engrais::components {

using composition::Context;
using composition::Parameters;

namespace {

geometry::Pose2 read_pose(const Parameters& p, geometry::Pose2 pose) {
  return {p.get<double>("x", pose.x), p.get<double>("y", pose.y), p.get<double>("yaw", pose.yaw)};
}

navigation::NavigatorParams read_params(const Parameters& p) {
  navigation::NavigatorParams n;
  n.period = p.get<double>("period", n.period);
  p.check(n.period > 0, "period", "must be positive (seconds)");
  n.max_message_age = p.get<double>("max_message_age", n.max_message_age);

  n.fuzzy.fll_path = p.get<std::string>("fll", ENGRAIS_DEFAULT_FLL);
  n.ratio_gain = p.get<double>("ratio_gain", n.ratio_gain);
  p.check(n.ratio_gain > 0, "ratio_gain", "must be positive");
  n.fuzzy.max_speed = p.get<double>("max_speed", n.fuzzy.max_speed);
  p.check(n.fuzzy.max_speed > 0, "max_speed", "must be positive (m/s)");

  const Parameters mounts = p.child("lidars");
  n.fusion.front_pose = read_pose(mounts.child("front"), n.fusion.front_pose);
  n.fusion.back_pose = read_pose(mounts.child("back"), n.fusion.back_pose);
  const Parameters fusion = p.child("fusion");
  n.fusion.same_slope_tolerance =
      fusion.get<double>("same_slope_tolerance", n.fusion.same_slope_tolerance);
  n.fusion.same_intercept_tolerance =
      fusion.get<double>("same_intercept_tolerance", n.fusion.same_intercept_tolerance);
  n.fusion.max_abs_slope = fusion.get<double>("max_abs_slope", n.fusion.max_abs_slope);

  const Parameters sel = p.child("selector");
  n.selector.num_lines =
      static_cast<std::size_t>(sel.get<std::uint64_t>("num_lines", n.selector.num_lines));
  sel.check(n.selector.num_lines >= 2 && n.selector.num_lines % 2 == 0, "num_lines",
            "must be even and >= 2");
  n.selector.init_samples =
      static_cast<std::size_t>(sel.get<std::uint64_t>("init_samples", n.selector.init_samples));
  n.selector.init_max_slope = sel.get<double>("init_max_slope", n.selector.init_max_slope);
  n.selector.init_opposite_tolerance =
      sel.get<double>("init_opposite_tolerance", n.selector.init_opposite_tolerance);
  n.selector.delta_start = sel.get<double>("delta_start", n.selector.delta_start);
  n.selector.delta_step = sel.get<double>("delta_step", n.selector.delta_step);
  n.selector.delta_max = sel.get<double>("delta_max", n.selector.delta_max);
  n.selector.hold_cycles =
      static_cast<std::size_t>(sel.get<std::uint64_t>("hold_cycles", n.selector.hold_cycles));
  n.selector.consistency_tolerance =
      sel.get<double>("consistency_tolerance", n.selector.consistency_tolerance);
  n.selector.consistency_angle = sel.get<double>("consistency_angle", n.selector.consistency_angle);
  n.selector.refine_spacing = sel.get<bool>("refine_spacing", n.selector.refine_spacing);
  n.selector.spacing_prior_weight =
      sel.get<double>("spacing_prior_weight", n.selector.spacing_prior_weight);
  n.selector.spacing_gate = sel.get<double>("spacing_gate", n.selector.spacing_gate);
  n.selector.slip_tolerance = sel.get<double>("slip_tolerance", n.selector.slip_tolerance);
  n.selector.jump_gate = sel.get<double>("jump_gate", n.selector.jump_gate);
  n.selector.jump_angle = sel.get<double>("jump_angle", n.selector.jump_angle);
  n.selector.jump_relock_cycles = static_cast<std::size_t>(
      sel.get<std::uint64_t>("jump_relock_cycles", n.selector.jump_relock_cycles));

  const Parameters lf = p.child("lane_filter");
  n.lane_filter.enabled = lf.get<bool>("enabled", n.lane_filter.enabled);
  n.lane_filter.offset_gain = lf.get<double>("offset_gain", n.lane_filter.offset_gain);
  n.lane_filter.angle_gain = lf.get<double>("angle_gain", n.lane_filter.angle_gain);
  n.lane_filter.offset_gate = lf.get<double>("offset_gate", n.lane_filter.offset_gate);
  n.lane_filter.angle_gate = lf.get<double>("angle_gate", n.lane_filter.angle_gate);
  n.lane_filter.max_rejects = lf.get<int>("max_rejects", n.lane_filter.max_rejects);
  lf.check(n.lane_filter.offset_gain > 0 && n.lane_filter.offset_gain <= 1 &&
               n.lane_filter.angle_gain > 0 && n.lane_filter.angle_gain <= 1,
           "offset_gain", "gains must be in (0, 1]");

  const Parameters cl = p.child("clearance");
  n.clearance.enabled = cl.get<bool>("enabled", n.clearance.enabled);
  n.clearance.near = cl.get<double>("near", n.clearance.near);
  n.clearance.far = cl.get<double>("far", n.clearance.far);
  n.clearance.band = cl.get<double>("band", n.clearance.band);
  n.clearance.wheel_outer = cl.get<double>("wheel_outer", n.clearance.wheel_outer);
  n.clearance.margin = cl.get<double>("margin", n.clearance.margin);
  n.clearance.max_shift = cl.get<double>("max_shift", n.clearance.max_shift);
  n.clearance.gain = cl.get<double>("gain", n.clearance.gain);
  cl.check(n.clearance.gain > 0 && n.clearance.gain <= 1, "gain", "must be in (0, 1]");

  const Parameters fsm = p.child("fsm");
  n.fsm.turn_times = fsm.get<int>("lanes", n.fsm.turn_times);
  fsm.check(n.fsm.turn_times >= 1, "lanes", "must be at least 1");
  n.fsm.body_length = fsm.get<double>("body_length", n.fsm.body_length);
  n.fsm.wheel_separation = fsm.get<double>("wheel_separation", n.fsm.wheel_separation);
  n.lane_filter.wheel_separation = n.fsm.wheel_separation;
  n.fsm.end_of_row_margin = fsm.get<double>("end_of_row_margin", n.fsm.end_of_row_margin);
  n.fsm.end_of_row_hits = fsm.get<int>("end_of_row_hits", n.fsm.end_of_row_hits);
  n.fsm.end_of_row_band = fsm.get<double>("end_of_row_band", n.fsm.end_of_row_band);
  n.fsm.end_of_row_points = fsm.get<int>("end_of_row_points", n.fsm.end_of_row_points);
  n.fsm.turn_clearance = fsm.get<double>("turn_clearance", n.fsm.turn_clearance);
  n.fsm.turn_begin_angle = fsm.get<double>("turn_begin_angle", n.fsm.turn_begin_angle);
  n.fsm.turn_merge_angle = fsm.get<double>("turn_merge_angle", n.fsm.turn_merge_angle);
  n.fsm.mid_centre_tolerance = fsm.get<double>("mid_centre_tolerance", n.fsm.mid_centre_tolerance);
  n.fsm.mid_centre_precision = fsm.get<double>("mid_centre_precision", n.fsm.mid_centre_precision);
  n.fsm.spin_speed = fsm.get<double>("spin_speed", n.fsm.spin_speed);
  n.fsm.mid_speed = fsm.get<double>("mid_speed", n.fsm.mid_speed);
  n.fsm.unit_speed = fsm.get<double>("unit_speed", n.fsm.unit_speed);
  n.fsm.stop_dwell = fsm.get<double>("stop_dwell", n.fsm.stop_dwell);
  n.fsm.stop_timeout = fsm.get<double>("stop_timeout", n.fsm.stop_timeout);
  n.fsm.lost_timeout = fsm.get<double>("lost_timeout", n.fsm.lost_timeout);
  n.fsm.lane_shift_side = fsm.get<int>("lane_shift_side", n.fsm.lane_shift_side);
  fsm.check(n.fsm.lane_shift_side == 1 || n.fsm.lane_shift_side == -1, "lane_shift_side",
            "must be +1 or -1");
  return n;
}

}  // namespace

class NavigatorComponent final : public composition::Component {
 public:
  explicit NavigatorComponent(Context& context)
      : context_(context),
        command_publisher_(context.publisher<engrais_msgs::msg::WheelCommand>("wheel_command")),
        state_publisher_(context.publisher<engrais_msgs::msg::NavState>("state")) {
    const Parameters& p = context.parameters();
    const navigation::NavigatorParams params = read_params(p);
    silence_timeout_ = p.get<double>("lidar_silence_timeout", 0.5);
    p.check(silence_timeout_ > 0, "lidar_silence_timeout", "must be positive (seconds)");
    frame_id_ = p.get<std::string>("frame_id", "base_link");
    try {
      navigator_ = std::make_unique<navigation::Navigator>(
          params, [this](std::string_view text) { context_.logger().debug(text); });
    } catch (const std::exception& e) {
      p.fail("fll", e.what());
    }
    context.subscribe<engrais_msgs::msg::LineSet>(
        "front_lines", [this](const std::shared_ptr<const engrais_msgs::msg::LineSet>& m) {
          on_lines(navigation::LidarId::Front, *m);
        });
    context.subscribe<engrais_msgs::msg::LineSet>(
        "back_lines", [this](const std::shared_ptr<const engrais_msgs::msg::LineSet>& m) {
          on_lines(navigation::LidarId::Back, *m);
        });
    // The lidar filters' points (lidar frame) feed the row-end test and the wheel clearance;
    // optional, so a graph without them keeps the lines-only behaviour.
    if (p.get<bool>("use_points", false)) {
      context.subscribe<engrais_msgs::msg::PointSet>(
          "front_points", [this](const std::shared_ptr<const engrais_msgs::msg::PointSet>& m) {
            on_points(navigation::LidarId::Front, *m);
          });
      context.subscribe<engrais_msgs::msg::PointSet>(
          "back_points", [this](const std::shared_ptr<const engrais_msgs::msg::PointSet>& m) {
            on_points(navigation::LidarId::Back, *m);
          });
    }
    context.timer(composition::from_seconds(params.period), [this] { step(); });
  }

 private:
  void on_lines(navigation::LidarId lidar, const engrais_msgs::msg::LineSet& message) {
    last_lines_ = context_.now();
    const double stamp = composition::to_seconds(composition::from_stamp(message.header().stamp()));
    for (const auto& why : navigator_->add_lines(lidar, stamp, to_lines(message))) {
      context_.logger().debug(why);
    }
  }

  void on_points(navigation::LidarId lidar, const engrais_msgs::msg::PointSet& message) {
    const double stamp = composition::to_seconds(composition::from_stamp(message.header().stamp()));
    for (const auto& why : navigator_->add_lines(lidar, stamp, {}, to_points(message))) {
      context_.logger().debug(why);
    }
  }

  void step() {
    const composition::Time now = context_.now();
    navigation::NavOutput out = navigator_->step(composition::to_seconds(now));
    std::string reason = out.reason;
    // Never drive blind: a silent lidar pipeline stops the wheels even if the FSM would go on.
    const double silence =
        last_lines_ ? composition::to_seconds(now - *last_lines_) : composition::to_seconds(now);
    const bool silent =
        silence > silence_timeout_ && out.nav.state != "End" && out.nav.state != "Initial";
    if (silent) {
      out.command = {};
      reason = "lidar silence: no line set for " + std::to_string(silence) + " s; wheels stopped";
      if (!silence_reported_) context_.logger().warn(reason);
      silence_reported_ = true;
    } else {
      silence_reported_ = false;
    }
    if (!std::isfinite(out.command.left) || !std::isfinite(out.command.right)) {
      reason = "non-finite wheel command replaced by a stop";
      context_.logger().error(reason);
      out.command = {};
    }
    if (out.transitioned) context_.logger().info() << "-> " << out.nav.state << ": " << out.reason;

    engrais_msgs::msg::WheelCommand command;
    command.header(make_header(now, frame_id_));
    command.left(out.command.left);
    command.right(out.command.right);
    command_publisher_.publish(std::move(command));

    engrais_msgs::msg::NavState state;
    state.header(make_header(now, frame_id_));
    state.state(out.nav.state);
    state.lane_index(static_cast<std::uint32_t>(out.nav.lane));
    state.ratio(out.nav.ratio.value_or(std::nan("")));
    state.angle(out.nav.angle.value_or(std::nan("")));
    state.row_spacing(out.nav.row_spacing);
    if (!reason.empty()) last_reason_ = reason;
    state.reason(last_reason_);
    for (const auto& slot : out.nav.lines) {
      auto m = to_message(slot.line);
      state.selected().push_back(m);
    }
    state_publisher_.publish(std::move(state));
  }

  Context& context_;
  composition::Publisher<engrais_msgs::msg::WheelCommand> command_publisher_;
  composition::Publisher<engrais_msgs::msg::NavState> state_publisher_;
  std::unique_ptr<navigation::Navigator> navigator_;
  std::optional<composition::Time> last_lines_;
  double silence_timeout_ = 0.5;
  bool silence_reported_ = false;
  std::string frame_id_;
  std::string last_reason_;
};

}  // namespace engrais::components

ENGRAIS_REGISTER_COMPONENT(
    engrais::components::NavigatorComponent, "engrais::Navigator",
    "front/back line sets -> wheel command: fusion, selection, fuzzy control, row-end FSM")
