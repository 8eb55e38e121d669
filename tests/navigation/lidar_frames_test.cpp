// The row selector and the obstacle detector tell the lidars apart by the frame id of what they
// receive (the robot section's lidars.*.frame_id), not by the port it arrives on: data is placed
// at the mount of the lidar whose frame it names, data of no lidar's frame is dropped, counted and
// warned about, data on the other lidar's port is placed by its frame and warned about.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "engrais/components/conversions.hpp"
#include "engrais/components/navigation_conversions.hpp"
#include "engrais/components/navigation_values.hpp"
#include "engrais/msgs/diagnostic_msgs.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/msgs/sensor_msgs.hpp"
#include "error_of.hpp"
#include "support/component_rig.hpp"
#include "test_helpers.hpp"

namespace engrais {
namespace {

using engrais_msgs::msg::CorridorCheck;
using engrais_msgs::msg::LineSet;
using engrais_msgs::msg::RowSelection;
using sensor_msgs::msg::LaserScan;
using std::chrono::milliseconds;

// Rows at y = +-0.6 and +-1.8 of the lidar's frame, ahead of it, as a line set in `frame`.
LineSet rows_in(const std::string& frame, composition::Time stamp) {
  LineSet m;
  m.header(components::make_header(stamp, frame));
  for (double b : {1.8, 0.6, -0.6, -1.8})
    m.lines().push_back(components::to_message(navtest::line(0.0, b, 0.2, 3.0, 20)));
  return m;
}

struct SelectorRig {
  testing::ComponentRig rig;
  std::vector<RowSelection> selections;
  std::unique_ptr<composition::Component> selector;
  composition::Publisher<LineSet> front;
  explicit SelectorRig(const std::string& params = "{}") {
    rig.context("probe").subscribe<RowSelection>(
        "/nav/selection", [this](const auto& m) { selections.push_back(*m); });
    selector = rig.make("engrais::RowSelector", "selector", params,
                        {{"front_lines", "/front/lines"},
                         {"back_lines", "/back/lines"},
                         {"selection", "/nav/selection"},
                         {"wheel_command", "/wheels/command"}});
    front = rig.context("findlines").publisher<LineSet>("/front/lines");
  }
  // One line set in `frame` on the front lidar's port at the start of each of `periods` periods.
  void see_on_front_port(const std::string& frame, int periods = 12) {
    for (int i = 0; i < periods; ++i) {
      front.publish(rows_in(frame, rig.now()));
      rig.run_for(milliseconds(250));
    }
  }
};

TEST(LidarFrames, TheSelectorDropsAndCountsLineSetsOfNoLidarsFrame) {
  SelectorRig s;
  s.see_on_front_port("laser", 3);
  ASSERT_EQ(s.selections.size(), 3u);
  for (const auto& selection : s.selections) {
    EXPECT_EQ(selection.rejected_inputs(), 1u);
    EXPECT_EQ(selection.status(), components::track_status::INITIALISING);
  }
  // Written once, its repeats counted: the frame, the port and the frames the robot has.
  std::size_t warnings = 0;
  for (const auto& e : s.rig.log->entries())
    if (e.level == composition::LogLevel::kWarn) ++warnings;
  EXPECT_EQ(warnings, 1u);
  EXPECT_TRUE(
      s.rig.log->contains("dropped data of frame 'laser' on front_lines: no lidar of the "
                          "robot has that frame (front: 'sick_front_link', back: "
                          "'sick_back_link')"));
}

TEST(LidarFrames, TheSelectorPlacesALineSetAtTheMountOfItsFrame) {
  SelectorRig front_frame;
  front_frame.see_on_front_port("sick_front_link");
  ASSERT_EQ(front_frame.selections.back().status(), components::track_status::TRACKING);
  EXPECT_EQ(front_frame.selections.back().rejected_inputs(), 0u);
  EXPECT_FALSE(front_frame.rig.log->contains("frame"));
  // The front lidar 0.5 m ahead of the robot centre: its rows from x = 0.7 m on.
  EXPECT_NEAR(front_frame.selections.back().lines()[1].line().x_min(), 0.7, 1e-9);

  // The back lidar's frame on the front port: the back lidar's mount (0.5 m behind the centre,
  // facing backward), so the same rows lie behind the robot, and a warning names the mix-up.
  SelectorRig back_frame;
  back_frame.see_on_front_port("sick_back_link");
  ASSERT_EQ(back_frame.selections.back().status(), components::track_status::TRACKING);
  EXPECT_EQ(back_frame.selections.back().rejected_inputs(), 0u);
  EXPECT_NEAR(back_frame.selections.back().lines()[1].line().x_max(), -0.7, 1e-9);
  EXPECT_TRUE(back_frame.rig.log->contains(
      "data of frame 'sick_back_link' on front_lines, the front lidar's port: placed at the back "
      "lidar's mount"));
}

TEST(LidarFrames, TheSelectorTakesTheFrameIdsFromItsLidarsBlock) {
  SelectorRig s("{lidars: {front: {frame_id: laser_front}, back: {frame_id: laser_back}}}");
  s.see_on_front_port("laser_front");
  EXPECT_EQ(s.selections.back().status(), components::track_status::TRACKING);
  EXPECT_EQ(s.selections.back().rejected_inputs(), 0u);
  testing::ComponentRig rig;
  const std::string same = composition::test_support::error_of([&] {
    rig.make("engrais::RowSelector", "selector", "{lidars: {back: {frame_id: sick_front_link}}}");
  });
  EXPECT_NE(same.find("lidars: parameter 'back': frame_id must differ from the front lidar's"),
            std::string::npos)
      << same;
  const std::string empty = composition::test_support::error_of(
      [&] { rig.make("engrais::RowSelector", "other", "{lidars: {front: {frame_id: ''}}}"); });
  EXPECT_NE(empty.find("frame_id"), std::string::npos) << empty;
}

// A wall 1 m away across the whole field of view, in `frame`.
LaserScan wall_scan(const std::string& frame, composition::Time stamp) {
  LaserScan m;
  m.header(components::make_header(stamp, frame));
  m.angle_min(-1.0f);
  m.angle_increment(0.01f);
  m.angle_max(1.0f);
  m.range_min(0.05f);
  m.range_max(10.0f);
  m.ranges(std::vector<float>(201, 1.0f));
  return m;
}

TEST(LidarFrames, TheObstacleDetectorChecksEachScanOnTheSideOfItsFrame) {
  testing::ComponentRig rig;
  std::vector<CorridorCheck> checks;
  rig.context("probe").subscribe<CorridorCheck>("/nav/corridor",
                                                [&](const auto& m) { checks.push_back(*m); });
  auto detector = rig.make("engrais::ObstacleDetector", "obstacles", "{diagnostics_period: 1.0}",
                           {{"front_scan", "/front/scan"},
                            {"back_scan", "/back/scan"},
                            {"corridor", "/nav/corridor"},
                            {"selection", "/nav/selection"},
                            {"diagnostics", "/diagnostics"}});
  std::vector<std::string> diagnostics;
  rig.context("monitor").subscribe<diagnostic_msgs::msg::DiagnosticArray>(
      "/diagnostics", [&](const auto& m) {
        for (const auto& s : m->status()) diagnostics.push_back(s.name() + ": " + s.message());
      });
  const auto front = rig.context("lidar").publisher<LaserScan>("/front/scan");
  front.publish(wall_scan("sick_front_link", rig.now()));
  rig.run_for(milliseconds(10));
  front.publish(wall_scan("sick_back_link", rig.now()));
  rig.run_for(milliseconds(10));
  front.publish(wall_scan("laser", rig.now()));
  rig.run_for(milliseconds(1000));
  // The front lidar's scan checks the corridor ahead, the back lidar's (on the front port) the
  // corridor behind; the one of no lidar's frame is dropped.
  ASSERT_EQ(checks.size(), 2u);
  EXPECT_EQ(checks[0].direction(), 1);
  EXPECT_EQ(checks[1].direction(), -1);
  EXPECT_TRUE(rig.log->contains("dropped data of frame 'laser' on front_scan"));
  EXPECT_TRUE(rig.log->contains("data of frame 'sick_back_link' on front_scan"));
  ASSERT_EQ(diagnostics.size(), 2u);
  EXPECT_NE(diagnostics[0].find("obstacles: front lidar: "), std::string::npos) << diagnostics[0];
  EXPECT_NE(diagnostics[0].find("; 1 scans of an unknown frame dropped"), std::string::npos)
      << diagnostics[0];
  EXPECT_EQ(diagnostics[1].find("dropped"), std::string::npos) << diagnostics[1];
}

}  // namespace
}  // namespace engrais
