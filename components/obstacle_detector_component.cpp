// engrais::ObstacleDetector: each lidar's scan, in the robot frame, checked for anything in the
// robot's corridor that is not a stem (engrais::obstacle); publishes one CorridorCheck per scan,
// the front lidar's for the corridor ahead, the back lidar's for the corridor behind.
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string_view>

#include "engrais/components/conversions.hpp"
#include "engrais/components/diagnostics.hpp"
#include "engrais/components/lidar_frames.hpp"
#include "engrais/components/mount_parameters.hpp"
#include "engrais/components/parameter_schema.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/robot_values.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/msgs/sensor_msgs.hpp"
#include "engrais/obstacle/corridor.hpp"

namespace engrais::components {

using composition::Context;
using composition::Parameters;

namespace {

using composition::ParameterTable;
using composition::Range;

ParameterTable<obstacle::CorridorParams> corridor_table() {
  using C = obstacle::CorridorParams;
  ParameterTable<C> t;
  t.number("half_width", &C::half_width, Range::above(0), "m", "half the corridor's width");
  t.number("body_end", &C::body_end, Range::at_least(0), "m",
           "the corridor starts this far from the robot centre");
  t.number("range", &C::range, Range::above(0), "m", "the corridor's length beyond body_end");
  t.number("cluster_gap", &C::cluster_gap, Range::above(0), "m",
           "returns closer than this along the scan are one blob");
  t.integer<int>("max_missing", &C::max_missing, Range::at_least(0), "beams",
                 "missing returns a blob may span");
  t.integer<int>("min_points", &C::min_points, Range::at_least(1), "returns",
                 "fewer returns are noise, not a thing");
  t.number("depth_step", &C::depth_step, Range::above(0), "m",
           "a jump in range larger than this splits a blob");
  t.number("stem_width", &C::stem_width, Range::above(0), "m", "a wider blob is an obstacle");
  t.number("leg_min_width", &C::leg_min_width, Range::at_least(0), "m",
           "a person's leg is at least this wide");
  t.number("leg_max_width", &C::leg_max_width, Range::above(0), "m",
           "and narrower than this (more than leg_min_width)");
  t.number("leg_pair_distance", &C::leg_pair_distance, Range::above(0), "m",
           "two legs are at most this far apart");
  t.number("wheel_outer", &C::wheel_outer, Range::at_least(0), "m",
           "the wheels' outer edges from the centre line (at most half_width)");
  t.number("min_row_gap", &C::min_row_gap, Range::at_least(0), "m",
           "closer returns of a row may be the same plant");
  t.number("row_gap", &C::row_gap, Range::above(0), "m",
           "a row's plants are at most this far apart (more than min_row_gap)");
  t.number("row_angle", &C::row_angle, Range::closed_open(0, 1.5707963267948966), "rad",
           "a row runs within this of the rows' direction");
  // The cross-field rules (leg and row gaps, wheel_outer within half_width) are the library's.
  t.validator([](const C& c) { obstacle::validate(c); }, "half_width");
  return t;
}

struct DetectorSettings {
  LidarMount front{{0.50, 0.0, 0.0}, "sick_front_link"};
  LidarMount back{{-0.50, 0.0, 3.141592653589793}, "sick_back_link"};
  obstacle::CorridorParams corridor;
  std::string frame_id = "base_link";
  double rows_timeout = 1.0;
};

const ParameterTable<DetectorSettings>& table() {
  static const ParameterTable<DetectorSettings> t = [] {
    using D = DetectorSettings;
    ParameterTable<D> t;
    t.block<D>(
        "lidars", [](D& d) -> D& { return d; }, lidar_pair_table<DetectorSettings>(),
        "the lidars' mounts and frame ids");
    t.block<obstacle::CorridorParams>("corridor", &D::corridor, corridor_table(),
                                      "the corridor checked on each side and its blobs");
    t.text("frame_id", &D::frame_id, "frame of the published checks");
    t.number("rows_timeout", &D::rows_timeout, Range::closed(0, 3600), "s",
             "older row directions (or none) are taken as along the robot");
    return t;
  }();
  return t;
}

}  // namespace

class ObstacleDetectorComponent final : public composition::Component {
 public:
  explicit ObstacleDetectorComponent(Context& context)
      : context_(context),
        publisher_(context.publisher<engrais_msgs::msg::CorridorCheck>("corridor")) {
    const Parameters& p = context.parameters();
    const DetectorSettings settings = table().read(p);
    mounts_[0] = settings.front.pose;
    mounts_[1] = settings.back.pose;
    frames_.emplace(settings.front.frame_id, settings.back.frame_id, context.logger(),
                    context.clock());
    params_ = settings.corridor;
    frame_id_ = settings.frame_id;
    context.subscribe<sensor_msgs::msg::LaserScan>(
        "front_scan", [this](const std::shared_ptr<const sensor_msgs::msg::LaserScan>& m) {
          on_scan(LidarFrames::kFront, "front_scan", *m);
        });
    context.subscribe<sensor_msgs::msg::LaserScan>(
        "back_scan", [this](const std::shared_ptr<const sensor_msgs::msg::LaserScan>& m) {
          on_scan(LidarFrames::kBack, "back_scan", *m);
        });
    // The rows' direction in the robot frame, from the row selector: the lane estimate's, or while
    // it initialises the direction of the rows it sees. Older than rows_timeout (or none yet),
    // the rows are taken to run along the robot.
    rows_timeout_ = composition::from_seconds(settings.rows_timeout);
    context.subscribe<engrais_msgs::msg::RowSelection>(
        "selection", [this](const std::shared_ptr<const engrais_msgs::msg::RowSelection>& m) {
          const double angle = m->estimate().valid() ? m->estimate().angle() : m->init_heading();
          if (!std::isfinite(angle)) return;
          rows_ = angle;
          rows_at_ = context_.now();
        });
    // Each lidar: connected (scans coming) and its rate, and what its corridor holds.
    report_diagnostics(context, [this] {
      std::vector<Diagnostic> out;
      const composition::Time now = context_.now();
      for (std::size_t i = 0; i < 2; ++i) {
        Side& s = sides_[i];
        Diagnostic d;
        d.name = context_.name() + ": " + (i == 0 ? "front" : "back") + " lidar";
        const double span = composition::to_seconds(now - s.since);
        const double rate = span > 0 ? static_cast<double>(s.scans) / span : 0.0;
        char text[200];
        if (s.scans == 0) {
          d.level = diagnostic_level::ERROR;
          d.message = s.last ? "no scan for " +
                                   std::to_string(composition::to_seconds(now - *s.last)) + " s"
                             : "no scan yet";
        } else {
          d.level = s.report.blocked ? diagnostic_level::WARN : diagnostic_level::OK;
          std::snprintf(text, sizeof text, "%.1f Hz; corridor %s", rate,
                        s.report.blocked ? s.report.what.c_str() : "clear");
          d.message = text;
        }
        d.add("rate_hz", std::to_string(rate)).add("blocked", s.report.blocked ? "true" : "false");
        if (s.report.blocked) d.add("distance_m", std::to_string(s.report.distance));
        if (s.rejected > 0) {
          // Scans on this lidar's port in a frame of no lidar: the lidar may be there but unplaced.
          if (d.level == diagnostic_level::OK) d.level = diagnostic_level::WARN;
          d.message += "; " + std::to_string(s.rejected) + " scans of an unknown frame dropped";
          d.add("rejected_scans", std::to_string(s.rejected));
        }
        s.scans = 0;
        s.rejected = 0;
        s.since = now;
        out.push_back(std::move(d));
      }
      frames_->flush();
      return out;
    });
  }

 private:
  // Each scan is placed at the mount of the lidar whose frame it names, whichever port it came
  // on; one of no lidar's frame is dropped.
  void on_scan(std::size_t port_lidar, std::string_view port,
               const sensor_msgs::msg::LaserScan& scan) {
    const auto placed = frames_->lidar_of(scan.header().frame_id(), port_lidar, port);
    if (!placed) {
      ++sides_[port_lidar].rejected;
      return;
    }
    const std::size_t lidar = *placed;
    const geometry::Pose2& mount = mounts_[lidar];
    const auto& ranges = scan.ranges();
    points_.resize(ranges.size());
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t i = 0; i < ranges.size(); ++i) {
      const double r = ranges[i];
      if (!std::isfinite(r) || r < scan.range_min() || r > scan.range_max()) {
        points_[i] = {nan, nan};
        continue;
      }
      const double a = scan.angle_min() + static_cast<double>(i) * scan.angle_increment();
      points_[i] = mount.apply({r * std::cos(a), r * std::sin(a)});
    }
    const int direction = lidar == 0 ? +1 : -1;
    const double rows = rows_at_ && context_.now() - *rows_at_ <= rows_timeout_ ? rows_ : 0.0;
    Side& side = sides_[lidar];
    const obstacle::CorridorReport report =
        obstacle::check_corridor(points_, {mount.x, mount.y}, direction, params_,
                                 static_cast<double>(scan.angle_increment()), rows, side.previous);
    side.previous.swap(points_);
    ++side.scans;
    side.last = context_.now();
    side.report = report;
    engrais_msgs::msg::CorridorCheck m;
    m.header(make_header(composition::from_stamp(scan.header().stamp()), frame_id_));
    m.direction(direction);
    m.blocked(report.blocked);
    m.what(report.what);
    m.distance(report.distance);
    m.width(report.width);
    m.lateral(report.lateral);
    m.blobs(static_cast<std::uint32_t>(report.blobs));
    publisher_.publish(std::move(m));
  }

  Context& context_;
  composition::Publisher<engrais_msgs::msg::CorridorCheck> publisher_;
  geometry::Pose2 mounts_[2];
  std::optional<LidarFrames> frames_;  // made once the parameters are read
  obstacle::CorridorParams params_;
  std::string frame_id_;
  std::vector<geometry::Point2> points_;
  double rows_ = 0.0;
  std::optional<composition::Time> rows_at_;
  composition::Duration rows_timeout_{};
  struct Side {
    std::size_t scans = 0;     // since the last diagnostics
    std::size_t rejected = 0;  // on its port in no lidar's frame, since the last diagnostics
    composition::Time since{};
    std::optional<composition::Time> last;
    obstacle::CorridorReport report;
    std::vector<geometry::Point2> previous;  // the last scan's points, for the corridor check
  };
  Side sides_[2];
};

}  // namespace engrais::components

ENGRAIS_REGISTER_COMPONENT(engrais::components::ObstacleDetectorComponent,
                           "engrais::ObstacleDetector",
                           "front/back laser scans, row selection -> corridor checks: anything "
                           "ahead or behind that is not a stem or a row's plant (lidars, "
                           "corridor, rows_timeout)")
ENGRAIS_REGISTER_PARAMETER_TABLE("engrais::ObstacleDetector", engrais::components::table,
                                 engrais::components::diagnostics_docs())
// The lidars' mounts from the graph's robot section, unless this block gives them.
ENGRAIS_REGISTER_ROBOT_VALUES("engrais::ObstacleDetector",
                              engrais::composition::lidar_mounts_and_frames({"front", "back"}))
