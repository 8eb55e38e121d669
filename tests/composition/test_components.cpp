// Test-only component types: a LaserScan subscriber (for type clashes with the demo counter), one
// with a required parameter, one with a nested parameter block, one that takes values of the
// robot section, and an echo that logs every count it receives (for the reproducibility test).
#include "test_components.hpp"

#include "engrais/composition/component.hpp"
#include "engrais/composition/robot_values.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/msgs/sensor_msgs.hpp"

namespace engrais::composition::testing {

std::string lines(const std::vector<std::string>& rows) {
  std::string text;
  for (const auto& r : rows) text += r + "\n";
  return text;
}

NestedLidar::NestedLidar(Context& context) {
  range_ = context.parameters().child("lidar").get<double>("range", 10.0);
}

Wheeled::Wheeled(Context& context) {
  track_ = context.parameters().get<double>("track", 0.0);
  const Parameters lidar = context.parameters().child("lidar");
  lidar_x_ = lidar.get<double>("x", 0.0);
  lidar.check(lidar_x_ < 5, "x", "must be less than 5 m");
}

namespace {

class ScanSink final : public Component {
 public:
  explicit ScanSink(Context& context) {
    context.subscribe<sensor_msgs::msg::LaserScan>(
        "scan", [](const std::shared_ptr<const sensor_msgs::msg::LaserScan>&) {});
  }
};

class NeedsGain final : public Component {
 public:
  explicit NeedsGain(Context& context) : gain_(context.parameters().require<double>("gain")) {}

 private:
  double gain_;
};

// Logs every count with a random draw from its own stream, so that a run's log depends on the
// clock, the message order and the seeding.
class Echo final : public Component {
 public:
  explicit Echo(Context& context) : context_(context), rng_(context.make_rng()) {
    context.subscribe<engrais_msgs::msg::Count>(
        "count", [this](const std::shared_ptr<const engrais_msgs::msg::Count>& m) {
          context_.logger().info()
              << "count " << m->value() << " at " << context_.now().count() << " draw " << rng_();
        });
  }

 private:
  Context& context_;
  std::mt19937_64 rng_;
};

}  // namespace
}  // namespace engrais::composition::testing

ENGRAIS_REGISTER_COMPONENT(engrais::composition::testing::ScanSink, "test::ScanSink",
                           "test: subscribes to a LaserScan")
ENGRAIS_REGISTER_COMPONENT(engrais::composition::testing::NeedsGain, "test::NeedsGain",
                           "test: requires the parameter 'gain'")
ENGRAIS_REGISTER_COMPONENT(engrais::composition::testing::NestedLidar, "test::NestedLidar",
                           "test: reads lidar.range")
ENGRAIS_REGISTER_COMPONENT(engrais::composition::testing::Echo, "test::Echo",
                           "test: logs every count it receives")
ENGRAIS_REGISTER_COMPONENT(engrais::composition::testing::Wheeled, "test::Wheeled",
                           "test: reads track and lidar.x")
ENGRAIS_REGISTER_ROBOT_VALUES("test::Wheeled",
                              std::vector<engrais::composition::RobotValue>{
                                  {"track", "track"}, {"lidars.front.x", "lidar.x"}})
