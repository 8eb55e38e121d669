// launch_cfg/robot.yaml parses, and every driver component in it builds from its parameters
// (constructors touch no hardware) with no unused or misspelt key.
#include <gtest/gtest.h>

#include <set>

#include "engrais/composition/graph.hpp"
#include "support/component_rig.hpp"

namespace engrais {
namespace {

TEST(RobotGraph, ParsesAndTheDriverComponentsAcceptTheirParameters) {
  const auto g = composition::load_graph(ENGRAIS_ROBOT_GRAPH);
  EXPECT_EQ(g.clock, composition::ClockKind::kSteady);
  EXPECT_EQ(g.hosts.size(), 7u);  // the six boards and the monitor
  EXPECT_FALSE(g.discovery_server.empty());
  EXPECT_FALSE(g.qos_of("/back/scan").reliable);
  EXPECT_TRUE(g.qos_of("/wheels/command").reliable);
  EXPECT_TRUE(g.qos_of("/safety/heartbeat").reliable);
  const std::set<std::string> drivers{"engrais::MotorBridge", "engrais::SickTim",
                                      "engrais::Heartbeat", "engrais::TeleopMixer",
                                      "engrais::Ps4Teleop"};
  std::size_t built = 0;
  for (const auto& c : g.components) {
    if (!drivers.count(c.type)) continue;
    testing::ComponentRig rig;
    composition::Context::Config config;
    config.name = c.name;
    config.type = c.type;
    config.origin = c.origin;
    config.parameters = composition::Parameters(c.parameters, g.file, "component '" + c.name + "'");
    config.topic_namespace = c.topic_namespace;
    config.remaps = c.remaps;
    config.log_sink = rig.log;
    composition::Context context(config, rig.bus);
    EXPECT_NO_THROW({
      auto component = composition::Registry::global().create(c.type, context, c.origin);
      context.parameters().check_all_used();
    }) << c.name;
    ++built;
  }
  EXPECT_EQ(built, 7u);
}

}  // namespace
}  // namespace engrais
