// engrais::LidarFilter: laser scan in, the points kept by the box/annulus filter out.
#include "engrais/components/conversions.hpp"
#include "engrais/components/parameter_schema.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/parameter_table.hpp"
#include "engrais/lidar_filter/lidar_filter.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/msgs/sensor_msgs.hpp"

namespace engrais::components {

using composition::Context;
using composition::Parameters;

namespace {

using composition::ParameterTable;
using composition::Range;
using lidar_filter::Config;

// An interval's two ends under their keys; an end left out is unbounded.
ParameterTable<Config> box_table() {
  ParameterTable<Config> t;
  const Range any = Range::any().allow_infinite();
  t.number(
      "x_min", [](Config& c) -> double& { return c.x.min; }, any, "m", "box, lidar frame");
  t.number(
      "x_max", [](Config& c) -> double& { return c.x.max; }, any, "m", "box, lidar frame");
  t.number(
      "y_min", [](Config& c) -> double& { return c.y.min; }, any, "m", "box, lidar frame");
  t.number(
      "y_max", [](Config& c) -> double& { return c.y.max; }, any, "m", "box, lidar frame");
  t.rule(
      "x_max", [](const Config& c) { return c.x.min <= c.x.max; }, "must be >= x_min");
  t.rule(
      "y_max", [](const Config& c) { return c.y.min <= c.y.max; }, "must be >= y_min");
  return t;
}

ParameterTable<Config> annulus_table() {
  ParameterTable<Config> t;
  const Range any = Range::any().allow_infinite();
  t.number(
      "r_min", [](Config& c) -> double& { return c.r.min; }, any, "m", "distance to the sensor");
  t.number(
      "r_max", [](Config& c) -> double& { return c.r.max; }, any, "m", "distance to the sensor");
  t.rule(
      "r_max", [](const Config& c) { return c.r.min <= c.r.max; }, "must be >= r_min");
  return t;
}

ParameterTable<Config> filter_table() {
  ParameterTable<Config> t;
  const auto self = [](Config& c) -> Config& { return c; };
  t.block<Config>("box", self, box_table(), "points kept inside x_min..x_max and y_min..y_max");
  t.block<Config>("annulus", self, annulus_table(), "points kept at r_min..r_max from the sensor");
  t.choice<lidar_filter::Combination>(
      "combination", &Config::combination,
      {{"intersection", lidar_filter::Combination::kIntersection},
       {"union", lidar_filter::Combination::kUnion}},
      "a point is kept inside both the box and the annulus, or inside either");
  return t;
}

const ParameterTable<Config>& table() {
  static const ParameterTable<Config> t = filter_table();
  return t;
}

}  // namespace

class LidarFilterComponent final : public composition::Component {
 public:
  explicit LidarFilterComponent(Context& context)
      : context_(context),
        filter_(table().read(context.parameters())),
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
ENGRAIS_REGISTER_PARAMETER_TABLE("engrais::LidarFilter", engrais::components::table)
