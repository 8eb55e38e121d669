// engrais::LidarFilter: laser scan in, the points kept by the box/annulus filter out.
#include "engrais/components/conversions.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/lidar_filter/lidar_filter.hpp"

namespace engrais::components {

using composition::Context;
using composition::Parameters;

namespace {

lidar_filter::Interval read_interval(const Parameters& p, const std::string& lo,
                                     const std::string& hi) {
  return {p.get<double>(lo, -lidar_filter::kUnbounded),
          p.get<double>(hi, lidar_filter::kUnbounded)};
}

lidar_filter::Config read_config(const Parameters& p) {
  lidar_filter::Config config;
  const Parameters box = p.child("box");
  config.x = read_interval(box, "x_min", "x_max");
  config.y = read_interval(box, "y_min", "y_max");
  const Parameters annulus = p.child("annulus");
  config.r = read_interval(annulus, "r_min", "r_max");
  const auto combination = p.get<std::string>("combination", "intersection");
  if (combination == "union") {
    config.combination = lidar_filter::Combination::kUnion;
  } else if (combination == "intersection") {
    config.combination = lidar_filter::Combination::kIntersection;
  } else {
    p.fail("combination", "must be 'union' or 'intersection', got '" + combination + "'");
  }
  try {
    config.validate();
  } catch (const std::invalid_argument& e) {
    p.fail("box", e.what());
  }
  return config;
}

}  // namespace

class LidarFilterComponent final : public composition::Component {
 public:
  explicit LidarFilterComponent(Context& context)
      : context_(context),
        filter_(read_config(context.parameters())),
        publisher_(context.publisher<engrais_msgs::msg::PointSet>("points")) {
    context.subscribe<sensor_msgs::msg::LaserScan>(
        "scan",
        [this](const std::shared_ptr<const sensor_msgs::msg::LaserScan>& scan) { on_scan(*scan); });
  }

 private:
  void on_scan(const sensor_msgs::msg::LaserScan& scan) {
    lidar_filter::ScanView view{scan.ranges(), scan.angle_min(), scan.angle_increment(),
                                scan.range_min(), scan.range_max()};
    auto message = std::make_shared<engrais_msgs::msg::PointSet>();
    message->header(scan.header());
    try {
      filter_.filter(view, points_);
    } catch (const std::invalid_argument& e) {
      // A corrupt scan is dropped with a reason; the robot's watchdogs handle the silence.
      context_.logger().warn() << "dropped scan from '" << scan.header().frame_id()
                               << "': " << e.what();
      return;
    }
    to_message(points_, *message);
    publisher_.publish(std::move(message));
  }

  Context& context_;
  lidar_filter::LidarFilter filter_;
  composition::Publisher<engrais_msgs::msg::PointSet> publisher_;
  geometry::PointSet points_;
};

}  // namespace engrais::components

ENGRAIS_REGISTER_COMPONENT(
    engrais::components::LidarFilterComponent, "engrais::LidarFilter",
    "laser scan -> points inside a box and/or annulus (box, annulus, combination)")
