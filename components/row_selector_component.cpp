// engrais::RowSelector: the line sets (and optionally points) of both lidars fused in the robot
// frame over each control period (docs/design/navigation.md, section 1), then row selection and
// prediction (sections 2-3); publishes the selection at the close of every period for the row
// FSM.
#include <chrono>
#include <cmath>
#include <optional>
#include <string_view>
#include <utility>

#include "engrais/components/lidar_frames.hpp"
#include "engrais/components/mount_parameters.hpp"
#include "engrais/components/navigation_conversions.hpp"
#include "engrais/components/parameter_schema.hpp"
#include "engrais/components/type_names.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/parameter_table.hpp"
#include "engrais/composition/repeat_limited_log.hpp"
#include "engrais/composition/robot_values.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/navigation/fusion_consistency.hpp"
#include "engrais/navigation/row_tracker.hpp"
#include "engrais/navigation/selector.hpp"

namespace engrais::components {

using composition::Context;
using composition::Parameters;

namespace {

using composition::ParameterTable;
using composition::Range;

ParameterTable<navigation::FusionParams> fusion_table() {
  using F = navigation::FusionParams;
  ParameterTable<F> t;
  t.number("same_slope_tolerance", &F::same_slope_tolerance, Range::at_least(0), "",
           "a front and a back line are one row within this slope difference");
  t.number("same_intercept_tolerance", &F::same_intercept_tolerance, Range::at_least(0), "m",
           "and within this intercept difference (robot frame)");
  t.number("max_abs_slope", &F::max_abs_slope, Range::above(0), "",
           "steeper (near-vertical) lines are dropped");
  return t;
}

ParameterTable<navigation::SelectorParams> selector_table() {
  using S = navigation::SelectorParams;
  ParameterTable<S> t;
  t.integer<std::size_t>("num_lines", &S::num_lines, Range::at_least(2), "rows",
                         "row slots around the robot, half on each side (even)");
  t.rule(
      "num_lines", [](const S& s) { return s.num_lines % 2 == 0; }, "must be even and >= 2");
  t.integer<std::size_t>("init_samples", &S::init_samples, Range::at_least(1), "periods",
                         "periods averaged for the row spacing at initialisation");
  t.number("init_max_angle", &S::init_max_angle, Range::open(0, 1.5), "rad",
           "an initial pair of rows runs within this of the robot's heading");
  t.number("init_same_angle", &S::init_same_angle, Range::above(0), "rad",
           "and is parallel within this");
  t.number("init_wheel_clearance", &S::init_wheel_clearance, Range::at_least(0), "m",
           "each of its rows at least this far from the robot centre");
  t.number("init_min_support", &S::init_min_support, Range::closed(0, 1), "",
           "support of each row relative to the side's best candidate (0: off)");
  t.number("init_interior_band", &S::init_interior_band, Range::open(0, 1), "m",
           "band width of the check that no row lies inside the lane");
  t.number("init_interior_ratio", &S::init_interior_ratio, Range::at_least(0), "",
           "a band holding this share of the weaker row's plants refuses the pair (0: off)");
  t.number("init_interior_contrast", &S::init_interior_contrast, Range::at_least(0), "",
           "and this many times the lane's average band");
  t.integer<std::size_t>("init_interior_min_plants", &S::init_interior_min_plants, Range::any(),
                         "plants", "and at least this many plants");
  t.number("min_row_spacing", &S::min_row_spacing, Range::above(0), "m",
           "a pair of rows is at least this far apart");
  t.number("max_row_spacing", &S::max_row_spacing, Range::above(0), "m",
           "and at most this (more than min_row_spacing)");
  t.rule(
      "max_row_spacing", [](const S& s) { return s.max_row_spacing > s.min_row_spacing; },
      "must exceed min_row_spacing");
  t.number("delta_start", &S::delta_start, Range::above(0), "m",
           "first tolerance of the expanding match");
  t.number("delta_step", &S::delta_step, Range::above(0), "m", "its step");
  t.number("delta_max", &S::delta_max, Range::above(0), "m",
           "its largest value (at least delta_start)");
  t.number("intercept_factor", &S::intercept_factor, Range::above(0), "",
           "intercept tolerance = intercept_factor * delta");
  t.integer<std::size_t>("hold_cycles", &S::hold_cycles, Range::any(), "periods",
                         "without odometry: periods without a match before the rows are lost");
  t.number("hold_distance", &S::hold_distance, Range::above(0), "m",
           "with odometry: kept rows stay usable until the robot has driven this far");
  t.number("hold_turn", &S::hold_turn, Range::above(0), "rad", "or turned this much");
  t.number("consistency_tolerance", &S::consistency_tolerance, Range::any(), "m",
           "a row implying a lane centre farther than this from the median is dropped (<= 0: off)");
  t.number("consistency_angle", &S::consistency_angle, Range::any(), "rad",
           "or a field angle farther than this");
  t.number("slip_tolerance", &S::slip_tolerance, Range::any(), "",
           "share of a spacing within which whole-slot slips are corrected (<= 0: off)");
  t.number("jump_gate", &S::jump_gate, Range::any(), "m",
           "a row moving the lane centre farther than this in one period is dropped (<= 0: off)");
  t.number("jump_angle", &S::jump_angle, Range::any(), "rad",
           "or the field angle farther than this");
  t.integer<std::size_t>(
      "jump_relock_cycles", &S::jump_relock_cycles, Range::any(), "periods",
      "after this many periods of every row dropped, they are taken as they are");
  t.flag("refine_spacing", &S::refine_spacing,
         "the row spacing keeps being estimated while tracking");
  t.number("spacing_prior_weight", &S::spacing_prior_weight, Range::at_least(0), "",
           "weight of the initial spacing in that estimate");
  t.number("spacing_gate", &S::spacing_gate, Range::at_least(0), "",
           "a period's spacing farther than this share from the estimate is ignored");
  // The selector's own checks (delta_max >= delta_start, ...), at the key they name.
  t.validator([](const S& s) { (void)navigation::Selector(s); }, "num_lines");
  return t;
}

ParameterTable<navigation::LaneEstimatorParams> estimator_table() {
  using E = navigation::LaneEstimatorParams;
  ParameterTable<E> t;
  t.number("offset_noise", &E::offset_noise, Range::at_least(0), "m/sqrt(m)",
           "lane centre noise per sqrt(m) driven (sideways slip)");
  t.number("angle_noise", &E::angle_noise, Range::at_least(0), "rad/sqrt(m)",
           "heading noise per sqrt(m) driven (unequal slip)");
  t.number("spin_noise", &E::spin_noise, Range::at_least(0), "rad/sqrt(rad)",
           "heading noise per sqrt(rad) turned in place");
  t.number("unknown_motion_offset", &E::unknown_motion_offset, Range::at_least(0), "m",
           "lane centre noise of a period without odometry");
  t.number("unknown_motion_angle", &E::unknown_motion_angle, Range::at_least(0), "rad",
           "heading noise of a period without odometry");
  t.number("row_scatter", &E::row_scatter, Range::above(0), "m", "one plant about its row line");
  t.number("min_offset_sigma", &E::min_offset_sigma, Range::above(0), "m",
           "a row's offset is never known better than this");
  t.number("min_angle_sigma", &E::min_angle_sigma, Range::above(0), "rad",
           "a row's angle is never known better than this");
  t.number("gate", &E::gate, Range::above(0), "",
           "measurements beyond this chi-square are rejected");
  t.integer<int>("max_rejects", &E::max_rejects, Range::at_least(0), "periods",
                 "rejected periods in a row before the estimate restarts from the rows");
  t.number("restart_min_information", &E::restart_min_information, Range::at_least(0), "",
           "information a restart needs");
  t.number("restart_max_angle", &E::restart_max_angle, Range::above(0), "rad",
           "no restart while the estimate's or the restarting rows run more steeply than this");
  t.number("correct_max_angle", &E::correct_max_angle, Range::above(0), "rad",
           "no line corrects the estimate while its rows run more steeply than this");
  return t;
}

struct MountCheckSettings {
  bool enabled = true;
  navigation::MountCheckParams params;
};

ParameterTable<MountCheckSettings> mount_check_table() {
  using M = MountCheckSettings;
  ParameterTable<M> t;
  t.flag("enabled", &M::enabled, "compare the lidars on shared rows (the mount_check output)");
  const auto param = [&t](const char* key, double navigation::MountCheckParams::*member,
                          Range range, const char* unit, const char* doc) {
    t.number(
        key, [member](M& m) -> double& { return m.params.*member; }, range, unit, doc);
  };
  using P = navigation::MountCheckParams;
  param("angle_threshold", &P::angle_threshold, Range::above(0), "rad",
        "the lidars disagree beyond this angle");
  param("offset_threshold", &P::offset_threshold, Range::above(0), "m",
        "or this offset at the robot centre");
  param("distance_constant", &P::distance_constant, Range::above(0), "m",
        "the disagreement is averaged over this distance driven");
  param("max_turn_rate", &P::max_turn_rate, Range::above(0), "rad/s",
        "periods turning faster are left out");
  param("min_distance", &P::min_distance, Range::at_least(0), "m",
        "valid once shared rows were driven along this far");
  param("persist_distance", &P::persist_distance, Range::at_least(0), "m",
        "reported once beyond a threshold over this distance");
  param("speed_without_odometry", &P::speed_without_odometry, Range::at_least(0), "m/s",
        "a period without odometry counts as this speed");
  param("min_extent", &P::min_extent, Range::at_least(0), "m", "shorter lines are not compared");
  t.integer<std::size_t>(
      "min_support", [](M& m) -> std::size_t& { return m.params.min_support; }, Range::any(),
      "points", "lines with fewer points are not compared");
  param("gate_angle", &P::gate_angle, Range::above(0), "rad",
        "a front and a back line are one row within this angle");
  param("gate_offset", &P::gate_offset, Range::above(0), "m", "and this offset");
  param("max_row_angle", &P::max_row_angle, Range::above(0), "rad",
        "lines farther from the heading are not rows to compare");
  param("max_scan_offset", &P::max_scan_offset, Range::at_least(0), "s",
        "line sets of the two lidars compared are at most this far apart");
  param("point_sigma", &P::point_sigma, Range::above(0), "m", "a row point's scatter");
  // The check once averaged over seconds; a graph still saying so would silently get metres.
  t.custom("time_constant",
           [](const Parameters& p, M&) {
             p.check(!p.has("time_constant"), "time_constant",
                     "the mount check averages over metres driven now: use distance_constant (m)");
           },
           {"time_constant", "(removed)", "", "", "", "an error: use distance_constant"});
  return t;
}

// The component's own settings around the row tracker's parameters.
struct SelectorSettings {
  double period = 0.25;
  navigation::RowTrackerParams tracker;
  std::string odometry = "command";
  std::string frame_id = "base_link";
  double still_after_silence = 0.0;
  bool use_points = false;
  MountCheckSettings mount_check;
  // The mounts go into tracker.fusion once read.
  LidarMount front{navigation::FusionParams{}.front_pose, "sick_front_link"};
  LidarMount back{navigation::FusionParams{}.back_pose, "sick_back_link"};
};

const ParameterTable<SelectorSettings>& table() {
  static const ParameterTable<SelectorSettings> t = [] {
    using S = SelectorSettings;
    ParameterTable<S> t;
    t.number("period", &S::period, Range::above(0), "s",
             "control period: the selection is published at its close");
    t.number(
        "max_message_age", [](S& s) -> double& { return s.tracker.max_message_age; },
        Range::above(0), "s", "messages stamped this long before the period are dropped");
    t.number(
        "reindex_fraction", [](S& s) -> double& { return s.tracker.reindex_fraction; },
        Range::above(0), "",
        "the robot's lane changes beyond this share of a spacing from its centre");
    t.integer<int>(
        "realign_after_missed", [](S& s) -> int& { return s.tracker.realign_after_missed; },
        Range::at_least(0), "periods",
        "after this many periods without a row found, the predicted rows follow the lane "
        "estimate (0: never)");
    t.block<S>(
        "lidars", [](S& s) -> S& { return s; }, lidar_pair_table<SelectorSettings>(),
        "the lidars' mounts in the robot frame and frame ids");
    t.block<navigation::FusionParams>(
        "fusion", [](S& s) -> navigation::FusionParams& { return s.tracker.fusion; },
        fusion_table(), "fusing the two lidars' lines");
    t.block<navigation::SelectorParams>(
        "selector", [](S& s) -> navigation::SelectorParams& { return s.tracker.selector; },
        selector_table(), "row selection and prediction");
    t.block<navigation::LaneEstimatorParams>(
        "estimator", [](S& s) -> navigation::LaneEstimatorParams& { return s.tracker.estimator; },
        estimator_table(), "the lane estimate (filter over rows and odometry)");
    t.number(
        "wheel_separation", [](S& s) -> double& { return s.tracker.odometry.wheel_separation; },
        Range::above(0), "m", "between the wheels' contact points (odometry)");
    t.number(
        "wheel_status_max_age", [](S& s) -> double& { return s.tracker.odometry.max_reading_age; },
        Range::above(0), "s", "an older wheel reading is an unknown speed");
    t.choice<std::string>(
        "odometry", &S::odometry,
        {{"wheel_status", "wheel_status"}, {"command", "command"}, {"none", "none"}},
        "the robot's motion from the wheels' status, the wheel command, or none");
    t.text("frame_id", &S::frame_id, "frame of the published selection");
    t.number("still_after_silence", &S::still_after_silence, Range::at_least(0), "s",
             "without line sets this long the robot is taken as standing still (0: never)");
    t.flag("use_points", &S::use_points, "take the filters' points too (row ends, clearance)");
    t.block<MountCheckSettings>("mount_check", &S::mount_check, mount_check_table(),
                                "the lidars' agreement on shared rows");
    return t;
  }();
  return t;
}

}  // namespace

class RowSelectorComponent final : public composition::Component {
 public:
  explicit RowSelectorComponent(Context& context)
      : context_(context),
        selection_publisher_(context.publisher<engrais_msgs::msg::RowSelection>("selection")),
        mount_log_(context.logger(), context.clock(), std::chrono::seconds(60)) {
    SelectorSettings settings = table().read(context.parameters());
    settings.tracker.fusion.front_pose = settings.front.pose;
    settings.tracker.fusion.back_pose = settings.back.pose;
    frames_.emplace(settings.front.frame_id, settings.back.frame_id, context.logger(),
                    context.clock());
    const navigation::RowTrackerParams& params = settings.tracker;
    // Where the robot's own motion comes from: the wheels' measured speeds (the motor bridges'
    // status, as on the robot), the wheel command this graph sends (a graph without wheel
    // status; the wheels' lag and slip are then unknown), or nowhere (rows only).
    const std::string& odometry = settings.odometry;
    frame_id_ = settings.frame_id;
    // After this long without a line set the robot stands still whatever the odometry says: the
    // FSM commands zero once the lidars are silent and the motor bridges stop by themselves
    // when central is silent. A link outage then leaves the lane estimate as it was rather
    // than growing uncertain for motion that cannot happen. 0: never assumed.
    still_after_silence_ = settings.still_after_silence;
    last_lines_ = context.now();  // silence counts from start-up until the first line set
    tracker_ = std::make_unique<navigation::RowTracker>(params);
    // The lidars' agreement on shared rows (fusion_consistency.hpp), on the mount_check port.
    // It needs the distance driven: with odometry none it assumes the cruise speed.
    if (settings.mount_check.enabled) {
      mount_check_ = std::make_unique<navigation::MountConsistency>(params.fusion,
                                                                    settings.mount_check.params);
      mount_check_publisher_ = context.publisher<engrais_msgs::msg::MountCheck>("mount_check");
    }

    context.subscribe<engrais_msgs::msg::LineSet>(
        "front_lines", [this](const std::shared_ptr<const engrais_msgs::msg::LineSet>& m) {
          on_lines(LidarFrames::kFront, "front_lines", *m);
        });
    context.subscribe<engrais_msgs::msg::LineSet>(
        "back_lines", [this](const std::shared_ptr<const engrais_msgs::msg::LineSet>& m) {
          on_lines(LidarFrames::kBack, "back_lines", *m);
        });
    // The lidar filters' points (lidar frame) feed the FSM's row-end test and the wheel
    // clearance; optional, so a graph without them keeps the lines-only behaviour.
    if (settings.use_points) {
      context.subscribe<engrais_msgs::msg::PointSet>(
          "front_points", [this](const std::shared_ptr<const engrais_msgs::msg::PointSet>& m) {
            on_points(LidarFrames::kFront, "front_points", *m);
          });
      context.subscribe<engrais_msgs::msg::PointSet>(
          "back_points", [this](const std::shared_ptr<const engrais_msgs::msg::PointSet>& m) {
            on_points(LidarFrames::kBack, "back_points", *m);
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
    context.timer(composition::from_seconds(settings.period), [this] { close_window(); });
  }

 private:
  static double stamp_of(const std_msgs::msg::Header& header) {
    return composition::to_seconds(composition::from_stamp(header.stamp()));
  }

  void log_rejected(const std::vector<std::string>& rejected) const {
    for (const auto& why : rejected) context_.logger().debug("rejected " + why);
  }

  // The lidar whose frame the message names, whichever port it came on; none: counted rejected.
  std::optional<navigation::LidarId> lidar_of(const std_msgs::msg::Header& header,
                                              std::size_t port_lidar, std::string_view port) {
    const auto lidar = frames_->lidar_of(header.frame_id(), port_lidar, port);
    if (!lidar) {
      tracker_->count_rejected();
      return std::nullopt;
    }
    return *lidar == LidarFrames::kFront ? navigation::LidarId::Front : navigation::LidarId::Back;
  }

  void on_lines(std::size_t port_lidar, std::string_view port,
                const engrais_msgs::msg::LineSet& message) {
    last_lines_ = context_.now();
    const auto lidar = lidar_of(message.header(), port_lidar, port);
    if (!lidar) return;
    const geometry::LineList lines = to_lines(message);
    if (mount_check_) mount_check_->add(*lidar, stamp_of(message.header()), lines);
    log_rejected(tracker_->add(*lidar, stamp_of(message.header()), lines));
  }

  void on_wheel(navigation::Wheel wheel, double stamp, double speed) {
    if (!tracker_->add_wheel_speed(wheel, stamp, speed))
      context_.logger().debug("rejected a non-finite wheel speed or stamp");
  }

  void on_points(std::size_t port_lidar, std::string_view port,
                 const engrais_msgs::msg::PointSet& message) {
    const auto lidar = lidar_of(message.header(), port_lidar, port);
    if (!lidar) return;
    log_rejected(tracker_->add(*lidar, stamp_of(message.header()), {}, to_points(message)));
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
    frames_->flush();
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
  std::optional<LidarFrames> frames_;  // made once the parameters are read
  composition::Time last_lines_{};
  double still_after_silence_ = 0.0;
  std::string frame_id_;
};

}  // namespace engrais::components

ENGRAIS_REGISTER_COMPONENT(engrais::components::RowSelectorComponent,
                           engrais::components::type_names::kRowSelector,
                           "front/back line sets (and points) -> row selection every period: "
                           "fusion in the robot frame, row selection and prediction")
ENGRAIS_REGISTER_PARAMETER_TABLE(engrais::components::type_names::kRowSelector,
                                 engrais::components::table)
// The lidars' mounts from the graph's robot section, unless this block gives them.
ENGRAIS_REGISTER_ROBOT_VALUES(engrais::components::type_names::kRowSelector,
                              engrais::composition::lidar_mounts_and_frames({"front", "back"}))
