// The clock offset estimate that the DDS bridge warns about and corrects stamps with.
#include <gtest/gtest.h>

#include "engrais/composition/clock_offset.hpp"
#include "engrais/composition/type_support.hpp"
#include "engrais/msgs/diagnostic_msgs.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/msgs/geometry_msgs.hpp"
#include "engrais/msgs/sensor_msgs.hpp"

namespace engrais::composition {
namespace {

Time at(double s) {
  return Time(from_seconds(s));
}

TEST(ClockOffsetEstimator, SmallestDelayOfTheWindowIsTheOffset) {
  ClockOffsetEstimator e(from_seconds(5.0));
  EXPECT_FALSE(e.min_delay().has_value());
  // The sender's clock 2 s behind: every delay is 2 s plus a latency of 1 to 9 ms.
  for (int i = 0; i < 200; ++i) {
    const double sent = 1000.0 + 0.04 * i;
    e.add(at(sent - 2.0), at(sent + 0.001 + 0.008 * ((i * 7) % 10) / 9.0));
  }
  ASSERT_TRUE(e.min_delay().has_value());
  EXPECT_NEAR(to_seconds(*e.min_delay()), 2.001, 1e-6);
  EXPECT_EQ(e.samples(), 200u);
}

TEST(ClockOffsetEstimator, FollowsAClockSteppedEitherWay) {
  ClockOffsetEstimator e(from_seconds(5.0));
  for (int i = 0; i <= 50; ++i) e.add(at(100.0 + 0.1 * i + 2.0), at(100.0 + 0.1 * i));
  EXPECT_NEAR(to_seconds(*e.min_delay()), -2.0, 1e-9);  // the sender 2 s ahead
  // Stepped back to agree: the delays grow, so the old minimum holds for one window...
  for (int i = 1; i <= 40; ++i) e.add(at(105.0 + 0.1 * i), at(105.0 + 0.1 * i + 0.001));
  EXPECT_NEAR(to_seconds(*e.min_delay()), -2.0, 1e-9);
  // ...and is forgotten after it.
  for (int i = 41; i <= 60; ++i) e.add(at(105.0 + 0.1 * i), at(105.0 + 0.1 * i + 0.001));
  EXPECT_NEAR(to_seconds(*e.min_delay()), 0.001, 1e-9);
  // Stepped forward again: followed at once.
  e.add(at(111.1 + 3.0), at(111.1));
  EXPECT_NEAR(to_seconds(*e.min_delay()), -3.0, 1e-9);
}

// A writer replaying its history to a reader that just matched, or after an outage: late samples
// that no clock explains. No estimate comes of them, only of a whole window of steady samples.
TEST(ClockOffsetEstimator, AReplayedBacklogIsNotTakenForAClockOffset) {
  ClockOffsetEstimator e(from_seconds(5.0), from_seconds(1.0));
  for (int i = 0; i < 100; ++i) e.add(at(10.0 + 0.01 * i), at(12.0 + 0.001 * i));  // 2 s late
  EXPECT_FALSE(e.min_delay().has_value());
  for (int i = 0; i <= 60; ++i) e.add(at(12.2 + 0.1 * i - 0.001), at(12.2 + 0.1 * i));
  ASSERT_TRUE(e.min_delay().has_value());
  EXPECT_NEAR(to_seconds(*e.min_delay()), 0.001, 1e-6);
  // An outage of 3 s, then the backlog again: no estimate until a window has passed anew.
  for (int i = 0; i < 30; ++i) e.add(at(18.3 + 0.1 * i), at(21.3 + 0.001 * i));
  EXPECT_FALSE(e.min_delay().has_value());
}

TEST(StampShift, MovesTheHeaderStampOfTypesWithAHeader) {
  const auto shift = type_support_for<engrais_msgs::msg::LineSet>().shift_stamp;
  ASSERT_NE(shift, nullptr);
  engrais_msgs::msg::LineSet lines;
  lines.header().stamp(to_stamp(at(10.25)));
  shift(&lines, from_seconds(-2.5));
  EXPECT_EQ(from_stamp(lines.header().stamp()), at(7.75));
  EXPECT_NE(type_support_for<sensor_msgs::msg::LaserScan>().shift_stamp, nullptr);
  EXPECT_NE(type_support_for<diagnostic_msgs::msg::DiagnosticArray>().shift_stamp, nullptr);
  EXPECT_EQ(type_support_for<geometry_msgs::msg::Pose2D>().shift_stamp, nullptr);  // no header
}

}  // namespace
}  // namespace engrais::composition
