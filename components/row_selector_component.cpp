// engrais::RowSelector: the line sets (and optionally points) of both lidars fused in the robot
// frame over each control period (docs/design/navigation.md, section 1), then row selection and
// prediction (sections 2-3); publishes the selection at the close of every period for the row
// FSM.
#include <chrono>
#include <cmath>
#include <utility>

#include "engrais/components/mount_parameters.hpp"
#include "engrais/components/navigation_conversions.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/repeat_limited_log.hpp"
#include "engrais/navigation/fusion_consistency.hpp"
#include "engrais/navigation/row_tracker.hpp"

namespace engrais::components {

using composition::Context;
using composition::Parameters;

namespace {

navigation::FusionParams read_fusion(const Parameters& p) {
  navigation::FusionParams f;
  const Parameters mounts = p.child("lidars");
  f.front_pose = read_mount(mounts.child("front"), f.front_pose);
  f.back_pose = read_mount(mounts.child("back"), f.back_pose);
  const Parameters fusion = p.child("fusion");
  f.same_slope_tolerance = fusion.get<double>("same_slope_tolerance", f.same_slope_tolerance);
  f.same_intercept_tolerance =
      fusion.get<double>("same_intercept_tolerance", f.same_intercept_tolerance);
  f.max_abs_slope = fusion.get<double>("max_abs_slope", f.max_abs_slope);
  return f;
}

std::size_t read_count(const Parameters& p, std::string_view key, std::size_t fallback) {
  return static_cast<std::size_t>(p.get<std::uint64_t>(key, fallback));
}

navigation::SelectorParams read_selector(const Parameters& sel) {
  navigation::SelectorParams s;
  s.num_lines = read_count(sel, "num_lines", s.num_lines);
  sel.check(s.num_lines >= 2 && s.num_lines % 2 == 0, "num_lines", "must be even and >= 2");
  s.init_samples = read_count(sel, "init_samples", s.init_samples);
  s.init_max_angle = sel.get<double>("init_max_angle", s.init_max_angle);
  s.init_same_angle = sel.get<double>("init_same_angle", s.init_same_angle);
  s.init_wheel_clearance = sel.get<double>("init_wheel_clearance", s.init_wheel_clearance);
  sel.check(s.init_max_angle > 0 && s.init_max_angle < 1.5 && s.init_same_angle > 0 &&
                s.init_wheel_clearance >= 0,
            "init_max_angle",
            "initialisation gates: 0 < init_max_angle < 1.5 rad, "
            "init_same_angle > 0, init_wheel_clearance >= 0");
  s.init_min_support = sel.get<double>("init_min_support", s.init_min_support);
  s.init_interior_band = sel.get<double>("init_interior_band", s.init_interior_band);
  s.init_interior_ratio = sel.get<double>("init_interior_ratio", s.init_interior_ratio);
  s.init_interior_contrast = sel.get<double>("init_interior_contrast", s.init_interior_contrast);
  sel.check(s.init_min_support >= 0 && s.init_min_support <= 1, "init_min_support",
            "must be in [0, 1]");
  sel.check(s.init_interior_band > 0 && s.init_interior_band < 1, "init_interior_band",
            "must be within 0..1 m");
  sel.check(s.init_interior_ratio >= 0 && std::isfinite(s.init_interior_ratio),
            "init_interior_ratio", "must be >= 0 (0 disables)");
  sel.check(s.init_interior_contrast >= 0 && std::isfinite(s.init_interior_contrast),
            "init_interior_contrast", "must be >= 0");
  s.min_row_spacing = sel.get<double>("min_row_spacing", s.min_row_spacing);
  s.max_row_spacing = sel.get<double>("max_row_spacing", s.max_row_spacing);
  sel.check(s.min_row_spacing > 0 && s.max_row_spacing > s.min_row_spacing &&
                std::isfinite(s.max_row_spacing),
            "max_row_spacing", "row spacing bounds: 0 < min_row_spacing < max_row_spacing (m)");
  s.delta_start = sel.get<double>("delta_start", s.delta_start);
  s.delta_step = sel.get<double>("delta_step", s.delta_step);
  s.delta_max = sel.get<double>("delta_max", s.delta_max);
  s.hold_cycles = read_count(sel, "hold_cycles", s.hold_cycles);
  s.hold_distance = sel.get<double>("hold_distance", s.hold_distance);
  sel.check(s.hold_distance > 0, "hold_distance", "must be positive (m)");
  s.hold_turn = sel.get<double>("hold_turn", s.hold_turn);
  sel.check(s.hold_turn > 0, "hold_turn", "must be positive (rad)");
  s.consistency_tolerance = sel.get<double>("consistency_tolerance", s.consistency_tolerance);
  s.consistency_angle = sel.get<double>("consistency_angle", s.consistency_angle);
  s.refine_spacing = sel.get<bool>("refine_spacing", s.refine_spacing);
  s.spacing_prior_weight = sel.get<double>("spacing_prior_weight", s.spacing_prior_weight);
  s.spacing_gate = sel.get<double>("spacing_gate", s.spacing_gate);
  s.slip_tolerance = sel.get<double>("slip_tolerance", s.slip_tolerance);
  s.jump_gate = sel.get<double>("jump_gate", s.jump_gate);
  s.jump_angle = sel.get<double>("jump_angle", s.jump_angle);
  s.jump_relock_cycles = read_count(sel, "jump_relock_cycles", s.jump_relock_cycles);
  return s;
}

navigation::LaneEstimatorParams read_estimator(const Parameters& p) {
  navigation::LaneEstimatorParams e;
  const auto non_negative = [&](std::string_view key, double& v) {
    v = p.get<double>(key, v);
    p.check(v >= 0 && std::isfinite(v), key, "must be finite and >= 0");
  };
  const auto positive = [&](std::string_view key, double& v) {
    v = p.get<double>(key, v);
    p.check(v > 0 && std::isfinite(v), key, "must be finite and positive");
  };
  non_negative("offset_noise", e.offset_noise);
  non_negative("angle_noise", e.angle_noise);
  non_negative("spin_noise", e.spin_noise);
  non_negative("unknown_motion_offset", e.unknown_motion_offset);
  non_negative("unknown_motion_angle", e.unknown_motion_angle);
  positive("row_scatter", e.row_scatter);
  positive("min_offset_sigma", e.min_offset_sigma);
  positive("min_angle_sigma", e.min_angle_sigma);
  positive("gate", e.gate);
  e.max_rejects = p.get<int>("max_rejects", e.max_rejects);
  p.check(e.max_rejects >= 0, "max_rejects", "must be >= 0");
  non_negative("restart_min_information", e.restart_min_information);
  positive("restart_max_angle", e.restart_max_angle);
  return e;
}

navigation::MountCheckParams read_mount_check(const Parameters& p) {
  navigation::MountCheckParams m;
  for (const auto& [key, value] : {std::pair{"angle_threshold", &m.angle_threshold},
                                   std::pair{"offset_threshold", &m.offset_threshold},
                                   std::pair{"distance_constant", &m.distance_constant},
                                   std::pair{"max_turn_rate", &m.max_turn_rate}}) {
    *value = p.get<double>(key, *value);
    p.check(*value > 0 && std::isfinite(*value), key, "must be finite and positive");
  }
  for (const auto& [key, value] :
       {std::pair{"min_distance", &m.min_distance},
        std::pair{"persist_distance", &m.persist_distance},
        std::pair{"speed_without_odometry", &m.speed_without_odometry}}) {
    *value = p.get<double>(key, *value);
    p.check(*value >= 0 && std::isfinite(*value), key, "must be finite and >= 0");
  }
  // The check once averaged over seconds; a graph still saying so would silently get metres.
  p.check(!p.has("time_constant"), "time_constant",
          "the mount check averages over metres driven now: use distance_constant (m)");
  return m;
}

}  // namespace

class RowSelectorComponent final : public composition::Component {
 public:
  explicit RowSelectorComponent(Context& context)
      : context_(context),
        selection_publisher_(context.publisher<engrais_msgs::msg::RowSelection>("selection")),
        mount_log_(context.logger(), context.clock(), std::chrono::seconds(60)) {
    const Parameters& p = context.parameters();
    const double period = p.get<double>("period", 0.25);
    p.check(period > 0, "period", "must be positive (seconds)");
    navigation::RowTrackerParams params;
    params.max_message_age = p.get<double>("max_message_age", params.max_message_age);
    p.check(params.max_message_age > 0, "max_message_age", "must be positive (seconds)");
    params.fusion = read_fusion(p);
    params.selector = read_selector(p.child("selector"));
    params.estimator = read_estimator(p.child("estimator"));
    params.odometry.wheel_separation =
        p.get<double>("wheel_separation", params.odometry.wheel_separation);
    p.check(params.odometry.wheel_separation > 0, "wheel_separation", "must be positive (m)");
    params.odometry.max_reading_age =
        p.get<double>("wheel_status_max_age", params.odometry.max_reading_age);
    p.check(params.odometry.max_reading_age > 0, "wheel_status_max_age",
            "must be positive (seconds)");
    // Where the robot's own motion comes from: the wheels' measured speeds (the motor bridges'
    // status, as on the robot), the wheel command this graph sends (a graph without wheel
    // status; the wheels' lag and slip are then unknown), or nowhere (rows only).
    const std::string odometry = p.get<std::string>("odometry", "command");
    p.check(odometry == "wheel_status" || odometry == "command" || odometry == "none", "odometry",
            "must be wheel_status, command or none, got '" + odometry + "'");
    frame_id_ = p.get<std::string>("frame_id", "base_link");
    // After this long without a line set the robot stands still whatever the odometry says: the
    // FSM commands zero once the lidars are silent and the motor bridges stop by themselves
    // when central is silent. A link outage then leaves the lane estimate as it was rather
    // than growing uncertain for motion that cannot happen. 0: never assumed.
    still_after_silence_ = p.get<double>("still_after_silence", 0.0);
    p.check(still_after_silence_ >= 0 && std::isfinite(still_after_silence_), "still_after_silence",
            "must be >= 0 (seconds; 0: never assumed)");
    last_lines_ = context.now();  // silence counts from start-up until the first line set
    tracker_ = std::make_unique<navigation::RowTracker>(params);
    // The lidars' agreement on shared rows (fusion_consistency.hpp), on the mount_check port.
    // It needs the distance driven: with odometry none it assumes the cruise speed.
    const Parameters check = p.child("mount_check");
    if (check.get<bool>("enabled", true)) {
      mount_check_ =
          std::make_unique<navigation::MountConsistency>(params.fusion, read_mount_check(check));
      mount_check_publisher_ = context.publisher<engrais_msgs::msg::MountCheck>("mount_check");
    }

    context.subscribe<engrais_msgs::msg::LineSet>(
        "front_lines", [this](const std::shared_ptr<const engrais_msgs::msg::LineSet>& m) {
          on_lines(navigation::LidarId::Front, *m);
        });
    context.subscribe<engrais_msgs::msg::LineSet>(
        "back_lines", [this](const std::shared_ptr<const engrais_msgs::msg::LineSet>& m) {
          on_lines(navigation::LidarId::Back, *m);
        });
    // The lidar filters' points (lidar frame) feed the FSM's row-end test and the wheel
    // clearance; optional, so a graph without them keeps the lines-only behaviour.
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
    if (odometry == "wheel_status") {
      context.subscribe<engrais_msgs::msg::WheelStatus>(
          "left_status", [this](const std::shared_ptr<const engrais_msgs::msg::WheelStatus>& m) {
            on_wheel(navigation::Wheel::Left, stamp_of(m->header()), m->speed());
          });
      context.subscribe<engrais_msgs::msg::WheelStatus>(
          "right_status", [this](const std::shared_ptr<const engrais_msgs::msg::WheelStatus>& m) {
            on_wheel(navigation::Wheel::Right, stamp_of(m->header()), m->speed());
          });
    } else if (odometry == "command") {
      context.subscribe<engrais_msgs::msg::WheelCommand>(
          "wheel_command", [this](const std::shared_ptr<const engrais_msgs::msg::WheelCommand>& m) {
            const double at = stamp_of(m->header());
            on_wheel(navigation::Wheel::Left, at, m->left());
            on_wheel(navigation::Wheel::Right, at, m->right());
          });
    }
    context.timer(composition::from_seconds(period), [this] { close_window(); });
  }

 private:
  static double stamp_of(const std_msgs::msg::Header& header) {
    return composition::to_seconds(composition::from_stamp(header.stamp()));
  }

  void log_rejected(const std::vector<std::string>& rejected) const {
    for (const auto& why : rejected) context_.logger().debug("rejected " + why);
  }

  void on_lines(navigation::LidarId lidar, const engrais_msgs::msg::LineSet& message) {
    last_lines_ = context_.now();
    const geometry::LineList lines = to_lines(message);
    if (mount_check_) mount_check_->add(lidar, stamp_of(message.header()), lines);
    log_rejected(tracker_->add(lidar, stamp_of(message.header()), lines));
  }

  void on_wheel(navigation::Wheel wheel, double stamp, double speed) {
    if (!tracker_->add_wheel_speed(wheel, stamp, speed))
      context_.logger().debug("rejected a non-finite wheel speed or stamp");
  }

  void on_points(navigation::LidarId lidar, const engrais_msgs::msg::PointSet& message) {
    log_rejected(tracker_->add(lidar, stamp_of(message.header()), {}, to_points(message)));
  }

  void close_window() {
    const composition::Time now = context_.now();
    const bool still = still_after_silence_ > 0 &&
                       now - last_lines_ > composition::from_seconds(still_after_silence_);
    const geometry::PointSet points = tracker_->close_window(composition::to_seconds(now), still);
    if (tracker_->last_update() == navigation::LaneUpdate::Restarted) {
      // Rare by design (a run of strong measurements against the estimate): worth a line.
      const auto& e = tracker_->selection().estimate;
      context_.logger().info() << "lane estimate restarted from the rows: centre " << e.centre
                               << " m, rows at " << e.angle << " rad";
    }
    engrais_msgs::msg::RowSelection message = to_message(tracker_->selection(), points);
    message.header(make_header(now, frame_id_));
    message.lidar_silence(composition::to_seconds(now - last_lines_));
    selection_publisher_.publish(std::move(message));
    if (mount_check_) publish_mount_check(now);
  }

  void publish_mount_check(composition::Time now) {
    const navigation::MountCheck& c =
        mount_check_->close_window(composition::to_seconds(now), tracker_->last_motion());
    const navigation::MountCheckParams& limits = mount_check_->params();
    engrais_msgs::msg::MountCheck m;
    m.header(make_header(now, frame_id_));
    m.valid(c.valid);
    m.angle(c.angle);
    m.offset(c.offset);
    m.angle_threshold(limits.angle_threshold);
    m.offset_threshold(limits.offset_threshold);
    m.exceeded(c.exceeded);
    m.observed(c.observed);
    m.pairs(static_cast<std::uint32_t>(c.pairs));
    mount_check_publisher_.publish(std::move(m));
    // One line per minute at most (the values are on the topic); the text is fixed so that the
    // log can count its repeats.
    if (c.exceeded)
      mount_log_.warn("the front and back lidars disagree on the rows beyond " +
                      std::to_string(limits.angle_threshold) + " rad or " +
                      std::to_string(limits.offset_threshold) +
                      " m: a lidar mount is not where the graph says (see the mount_check "
                      "topic; engrais-calibrate measures the mounts)");
    mount_log_.flush();
  }

  Context& context_;
  composition::Publisher<engrais_msgs::msg::RowSelection> selection_publisher_;
  std::unique_ptr<navigation::RowTracker> tracker_;
  std::unique_ptr<navigation::MountConsistency> mount_check_;
  composition::Publisher<engrais_msgs::msg::MountCheck> mount_check_publisher_;
  composition::RepeatLimitedLog mount_log_;
  composition::Time last_lines_{};
  double still_after_silence_ = 0.0;
  std::string frame_id_;
};

}  // namespace engrais::components

ENGRAIS_REGISTER_COMPONENT(engrais::components::RowSelectorComponent, "engrais::RowSelector",
                           "front/back line sets (and points) -> row selection every period: "
                           "fusion in the robot frame, row selection and prediction")
