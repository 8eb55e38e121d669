// engrais::SimulatedField: stands in for both lidars and both wheels, and knows the truth. It
// steps the simulated robot at a fixed physics rate on the graph clock, publishes each lidar's
// scan, each wheel's status (as the Ez-Wheel bridge does) and the true pose, and takes wheel
// commands. Scoring the run, ending it and writing its files is the referee's
// (engrais::SimReferee, sim_referee.hpp): the field tells it, once, which world this is (field,
// profile, robot sizes) and then every physics step's true pose.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engrais/composition/component.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/msgs/sensor_msgs.hpp"
#include "engrais/sim/simulation.hpp"

namespace engrais::drivers {

class SimulatedFieldComponent final : public composition::Component {
 public:
  explicit SimulatedFieldComponent(composition::Context& context);
  void start() override;

 private:
  void step();
  void publish_scan(std::size_t lidar, composition::Time now);
  void publish_true_pose(composition::Time now);

  composition::Context& context_;
  std::unique_ptr<sim::Simulation> simulation_;
  std::vector<composition::Publisher<sensor_msgs::msg::LaserScan>> scan_publishers_;
  composition::Publisher<engrais_msgs::msg::Pose2DStamped> truth_publisher_;
  composition::Publisher<engrais_msgs::msg::TruePose> true_pose_publisher_;
  composition::Publisher<engrais_msgs::msg::SimWorld> world_publisher_;
  composition::Publisher<engrais_msgs::msg::WheelStatus> left_status_;
  composition::Publisher<engrais_msgs::msg::WheelStatus> right_status_;
  engrais_msgs::msg::SimWorld world_;
  std::uint64_t truth_every_ = 4;
  std::uint64_t ticks_ = 0;
  // The motor bridges stop a wheel whose commands (or central's heartbeat) have gone silent; the
  // simulated wheels do the same after command_timeout (0: they keep the last command).
  double command_timeout_ = 0.0;
  std::optional<composition::Time> last_command_;
  bool command_timed_out_ = false;
};

}  // namespace engrais::drivers
