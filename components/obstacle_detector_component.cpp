// engrais::ObstacleDetector: each lidar's scan, in the robot frame, checked for anything in the
// robot's corridor that is not a stem (engrais::obstacle); publishes one CorridorCheck per scan,
// the front lidar's for the corridor ahead, the back lidar's for the corridor behind.
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "engrais/components/conversions.hpp"
#include "engrais/components/diagnostics.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/obstacle/corridor.hpp"

namespace engrais::components {

using composition::Context;
using composition::Parameters;

namespace {

geometry::Pose2 read_mount(const Parameters& p, geometry::Pose2 pose) {
  return {p.get<double>("x", pose.x), p.get<double>("y", pose.y), p.get<double>("yaw", pose.yaw)};
}

obstacle::CorridorParams read_corridor(const Parameters& p) {
  obstacle::CorridorParams c;
  c.half_width = p.get<double>("half_width", c.half_width);
  c.body_end = p.get<double>("body_end", c.body_end);
  c.range = p.get<double>("range", c.range);
  c.cluster_gap = p.get<double>("cluster_gap", c.cluster_gap);
  c.max_missing = p.get<int>("max_missing", c.max_missing);
  c.depth_step = p.get<double>("depth_step", c.depth_step);
  c.min_points = p.get<int>("min_points", c.min_points);
  c.stem_width = p.get<double>("stem_width", c.stem_width);
  c.leg_min_width = p.get<double>("leg_min_width", c.leg_min_width);
  c.leg_max_width = p.get<double>("leg_max_width", c.leg_max_width);
  c.leg_pair_distance = p.get<double>("leg_pair_distance", c.leg_pair_distance);
  c.wheel_outer = p.get<double>("wheel_outer", c.wheel_outer);
  c.min_row_gap = p.get<double>("min_row_gap", c.min_row_gap);
  c.row_gap = p.get<double>("row_gap", c.row_gap);
  c.row_angle = p.get<double>("row_angle", c.row_angle);
  try {
    obstacle::validate(c);
  } catch (const std::invalid_argument& e) {
    p.fail("range", e.what());
  }
  return c;
}

}  // namespace

class ObstacleDetectorComponent final : public composition::Component {
 public:
  explicit ObstacleDetectorComponent(Context& context)
      : context_(context),
        publisher_(context.publisher<engrais_msgs::msg::CorridorCheck>("corridor")) {
    const Parameters& p = context.parameters();
    const Parameters mounts = p.child("lidars");
    mounts_[0] = read_mount(mounts.child("front"), {0.50, 0.0, 0.0});
    mounts_[1] = read_mount(mounts.child("back"), {-0.50, 0.0, 3.141592653589793});
    params_ = read_corridor(p.child("corridor"));
    frame_id_ = p.get<std::string>("frame_id", "base_link");
    context.subscribe<sensor_msgs::msg::LaserScan>(
        "front_scan",
        [this](const std::shared_ptr<const sensor_msgs::msg::LaserScan>& m) { on_scan(0, *m); });
    context.subscribe<sensor_msgs::msg::LaserScan>(
        "back_scan",
        [this](const std::shared_ptr<const sensor_msgs::msg::LaserScan>& m) { on_scan(1, *m); });
    // The rows' direction in the robot frame, from the row selector: the lane estimate's, or while
    // it initialises the direction of the rows it sees. Older than rows_timeout (or none yet),
    // the rows are taken to run along the robot.
    const double rows_timeout = p.get<double>("rows_timeout", 1.0);
    p.check(rows_timeout >= 0.0 && rows_timeout <= 3600.0, "rows_timeout",
            "must be within 0..3600 s");
    rows_timeout_ = composition::from_seconds(rows_timeout);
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
          d.level = msgs::kDiagnosticError;
          d.message = s.last ? "no scan for " +
                                   std::to_string(composition::to_seconds(now - *s.last)) + " s"
                             : "no scan yet";
        } else {
          d.level = s.report.blocked ? msgs::kDiagnosticWarn : msgs::kDiagnosticOk;
          std::snprintf(text, sizeof text, "%.1f Hz; corridor %s", rate,
                        s.report.blocked ? s.report.what.c_str() : "clear");
          d.message = text;
        }
        d.add("rate_hz", std::to_string(rate)).add("blocked", s.report.blocked ? "true" : "false");
        if (s.report.blocked) d.add("distance_m", std::to_string(s.report.distance));
        s.scans = 0;
        s.since = now;
        out.push_back(std::move(d));
      }
      return out;
    });
  }

 private:
  void on_scan(std::size_t lidar, const sensor_msgs::msg::LaserScan& scan) {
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
  obstacle::CorridorParams params_;
  std::string frame_id_;
  std::vector<geometry::Point2> points_;
  double rows_ = 0.0;
  std::optional<composition::Time> rows_at_;
  composition::Duration rows_timeout_{};
  struct Side {
    std::size_t scans = 0;  // since the last diagnostics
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
