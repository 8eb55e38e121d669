// Heartbeat watchdog, command hold and schedule on a synthetic clock.
#include <gtest/gtest.h>

#include "engrais/safety/watchdog.hpp"

namespace engrais::safety {
namespace {

using std::chrono::milliseconds;
Time ms(int v) {
  return milliseconds(v);
}

TEST(HeartbeatWatchdog, SilenceOverHalfASecondStops) {
  HeartbeatWatchdog w;  // 500 ms by default
  EXPECT_FALSE(w.motion_allowed(ms(0)));
  EXPECT_NE(w.reason(ms(0)).find("no heartbeat"), std::string::npos);
  w.on_heartbeat(ms(100), "central", false);
  EXPECT_TRUE(w.motion_allowed(ms(100)));
  EXPECT_TRUE(w.motion_allowed(ms(600)));  // exactly 500 ms: still alive
  EXPECT_FALSE(w.motion_allowed(ms(601)));
  EXPECT_NE(w.reason(ms(700)).find("silent for 0.600 s"), std::string::npos) << w.reason(ms(700));
  w.on_heartbeat(ms(700), "central", false);
  EXPECT_TRUE(w.motion_allowed(ms(700)));
}

TEST(HeartbeatWatchdog, EmergencyStopsAndHoldsUntilTheSameSenderReleases) {
  HeartbeatWatchdog w;
  w.on_heartbeat(ms(0), "central", false);
  w.on_heartbeat(ms(10), "teleop", true);
  w.on_heartbeat(ms(20), "central", false);  // another sender's "false" does not release
  EXPECT_FALSE(w.motion_allowed(ms(20)));
  EXPECT_NE(w.reason(ms(20)).find("'teleop'"), std::string::npos);
  // The teleop goes silent: its emergency still holds.
  w.on_heartbeat(ms(2000), "central", false);
  EXPECT_FALSE(w.motion_allowed(ms(2000)));
  w.on_heartbeat(ms(2010), "teleop", false);
  EXPECT_TRUE(w.motion_allowed(ms(2010)));
}

TEST(CommandHold, HoldsTheLastValueUntilStale) {
  CommandHold h(milliseconds(1000));
  EXPECT_FALSE(h.ever_set());
  EXPECT_EQ(h.value(ms(0)), 0.0);
  h.set(ms(0), 0.4);
  EXPECT_EQ(h.value(ms(999)), 0.4);
  EXPECT_EQ(h.value(ms(1000)), 0.4);
  EXPECT_EQ(h.value(ms(1001)), 0.0);
  h.set(ms(1100), -0.2);
  EXPECT_EQ(h.value(ms(1100)), -0.2);
}

TEST(PeriodicSchedule, FiresOncePerPeriodWithoutBursts) {
  PeriodicSchedule s(milliseconds(20));
  int fired = 0;
  for (int t = 0; t <= 200; t += 5) fired += s.due(ms(t)) ? 1 : 0;
  EXPECT_EQ(fired, 11);  // 0, 20, ..., 200
  EXPECT_FALSE(s.due(ms(201)));
  EXPECT_TRUE(s.due(ms(1000)));   // late: one firing...
  EXPECT_FALSE(s.due(ms(1005)));  // ...then re-anchored, no catch-up burst
  EXPECT_TRUE(s.due(ms(1020)));
  EXPECT_EQ(s.remaining(ms(1025)), milliseconds(15));
  EXPECT_EQ(s.remaining(ms(1050)), milliseconds(0));
}

}  // namespace
}  // namespace engrais::safety
