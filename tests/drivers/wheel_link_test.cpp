// The wheel link against a simulated Ez-Wheel on a synthetic clock.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engrais/ezwheel/wheel_link.hpp"
#include "support/fake_ezwheel.hpp"

namespace engrais::ezwheel {
namespace {

using std::chrono::milliseconds;
using testing::FakeEzWheel;

struct Rig {
  explicit Rig(WheelLinkConfig c = {}) : link(channel, c) {}

  // Advances the synthetic clock in 5 ms steps; the wheel answers between steps.
  void run_to(int end_ms) {
    for (; t_ms <= end_ms; t_ms += 5) {
      link.update(milliseconds(t_ms));
      const auto reply = wheel.handle(channel.sent);
      channel.sent.clear();
      channel.incoming.insert(channel.incoming.end(), reply.begin(), reply.end());
      if (beating) link.on_heartbeat(milliseconds(t_ms), "central", false);
      if (auto r = link.take_reading()) readings.push_back(*r);
      for (auto& e : link.take_events()) events.push_back(e);
    }
  }
  std::vector<int> velocity_write_times() const {
    std::vector<int> out;
    for (std::size_t i = 0; i < wheel.requests.size(); ++i) {
      if (wheel.requests[i].type == kRequestWrite) out.push_back(static_cast<int>(i));
    }
    return out;
  }
  bool logged(const std::string& needle) const {
    return std::any_of(events.begin(), events.end(),
                       [&](const std::string& e) { return e.find(needle) != std::string::npos; });
  }

  MemoryChannel channel;
  FakeEzWheel wheel;
  WheelLink link;
  int t_ms = 0;
  bool beating = true;
  std::vector<WheelReading> readings;
  std::vector<std::string> events;
};

TEST(WheelLink, ResendsTheHeldCommandEvery20ms) {
  Rig rig;
  rig.link.on_command(milliseconds(0), 0.5);  // 0.5 m/s = 1.8 km/h = 18 units
  rig.run_to(1000);
  // 0, 20, ..., 1000 ms: 51 writes, each the same held command.
  EXPECT_EQ(rig.link.stats().velocity_writes, 51u);
  EXPECT_EQ(rig.wheel.last_velocity(), 18);
  EXPECT_EQ(rig.link.stats().timeouts, 0u);
  // The reads are squeezed in between writes, never instead of one.
  EXPECT_GT(rig.link.stats().reads, 0u);
}

TEST(WheelLink, ClampsAndPicksTheDirectionOfTheSide) {
  WheelLinkConfig left;
  left.forward_is_clockwise = false;
  left.max_speed = 1.0;
  Rig rig(left);
  rig.link.on_command(milliseconds(0), 5.0);
  rig.run_to(40);
  EXPECT_EQ(rig.wheel.last_velocity(), -36);  // 1 m/s = 3.6 km/h, counter-clockwise
  rig.link.on_command(milliseconds(45), -0.25);
  rig.run_to(80);
  EXPECT_EQ(rig.wheel.last_velocity(), 9);  // backward on this side is clockwise
}

TEST(WheelLink, StopsWhenTheHeartbeatIsSilentOrInEmergency) {
  Rig rig;
  rig.run_to(100);
  rig.link.on_command(milliseconds(100), 0.5);
  rig.run_to(200);
  EXPECT_EQ(rig.wheel.last_velocity(), 18);
  rig.beating = false;  // last heartbeat at 200 ms
  rig.link.on_command(milliseconds(300), 0.5);
  rig.run_to(700);
  EXPECT_EQ(rig.wheel.last_velocity(), 18);  // 500 ms not yet exceeded
  rig.link.on_command(milliseconds(705), 0.5);
  rig.run_to(740);
  EXPECT_EQ(rig.wheel.last_velocity(), 0);
  EXPECT_TRUE(rig.logged("wheel stopped: heartbeat silent")) << rig.events.back();
  rig.beating = true;
  rig.run_to(800);
  EXPECT_EQ(rig.wheel.last_velocity(), 18);
  rig.link.on_heartbeat(milliseconds(805), "teleop", true);
  rig.run_to(840);
  EXPECT_EQ(rig.wheel.last_velocity(), 0);
  EXPECT_TRUE(rig.logged("emergency reported by 'teleop'"));
}

TEST(WheelLink, ASilentHeartbeatIsLoggedOnceNotAtEveryUpdate) {
  // The stop reason carries the length of the silence, which changes at every 5 ms update; the
  // event must follow the state, not the text.
  Rig rig;
  rig.run_to(100);
  rig.beating = false;
  for (int t = 100; t <= 3000; t += 100) rig.link.on_command(milliseconds(t), 0.5);
  rig.run_to(3000);
  const auto silent = std::count_if(rig.events.begin(), rig.events.end(), [](const auto& e) {
    return e.find("wheel stopped: heartbeat silent") != std::string::npos;
  });
  EXPECT_EQ(silent, 1);
  rig.beating = true;
  rig.run_to(3100);
  EXPECT_EQ(rig.events.back(), "wheel released: commands are forwarded");
  rig.beating = false;
  rig.run_to(4000);
  EXPECT_EQ(std::count_if(rig.events.begin(), rig.events.end(),
                          [](const auto& e) {
                            return e.find("wheel stopped: heartbeat silent") != std::string::npos;
                          }),
            2);
}

TEST(WheelLink, StopsWhenTheCommandIsStale) {
  WheelLinkConfig c;
  c.command_timeout = milliseconds(300);
  Rig rig(c);
  rig.link.on_command(milliseconds(0), 0.3);
  rig.run_to(300);
  EXPECT_NE(rig.wheel.last_velocity().value_or(0), 0);
  rig.run_to(340);
  EXPECT_EQ(rig.wheel.last_velocity(), 0);
  EXPECT_TRUE(rig.logged("command older"));
}

TEST(WheelLink, PollsVelocityAndBattery) {
  Rig rig;
  rig.run_to(1000);
  ASSERT_GE(rig.readings.size(), 3u);
  const WheelReading& r = rig.readings.back();
  EXPECT_NEAR(r.speed, 32.2 / 3.6, 1e-12);  // clockwise = forward on this side
  EXPECT_EQ(r.battery_percent, 66);
  ASSERT_TRUE(r.structure);
  EXPECT_EQ(r.structure->torque, 35);
  // A round starts every 250 ms; it ends when its three reads fit between velocity writes.
  const auto gap = rig.readings[2].stamp - rig.readings[1].stamp;
  EXPECT_GE(gap, milliseconds(230));
  EXPECT_LE(gap, milliseconds(270));
}

TEST(WheelLink, SessionIdsAdvanceOnAnsweredExchangesOnly) {
  Rig rig;
  rig.wheel.faults = {FakeEzWheel::Fault::kNone, FakeEzWheel::Fault::kSilent};
  rig.run_to(60);
  const auto& q = rig.wheel.requests;
  ASSERT_GE(q.size(), 3u);
  EXPECT_EQ(q[0].session, 0x10);
  EXPECT_EQ(q[1].session, 0x11);
  EXPECT_EQ(q[2].session, 0x11);  // no answer to 0x11: it is reused
  rig.run_to(2000);
  for (const auto& r : q) {
    EXPECT_GE(r.session, 0x10);
    EXPECT_LE(r.session, 0x1F);
  }
  EXPECT_EQ(rig.link.stats().timeouts, 1u);
}

TEST(WheelLink, SurvivesEveryKindOfBadAnswer) {
  Rig rig;
  using F = FakeEzWheel::Fault;
  rig.wheel.faults = {F::kError, F::kBadCrc, F::kWrongSession, F::kGarbageFirst, F::kNone};
  rig.link.on_command(milliseconds(0), 0.5);
  rig.run_to(500);
  const auto& s = rig.link.stats();
  EXPECT_EQ(s.error_responses, 1u);
  EXPECT_EQ(s.wrong_session, 1u);
  EXPECT_GE(s.bad_bytes, 1u);
  EXPECT_TRUE(rig.logged("error frame"));
  EXPECT_TRUE(rig.logged("ignored response with session"));
  EXPECT_FALSE(rig.link.link_lost());
  EXPECT_EQ(rig.wheel.last_velocity(), 18);
}

TEST(WheelLink, ReportsALostWheelAndItsReturn) {
  Rig rig;
  rig.wheel.faults.assign(8, FakeEzWheel::Fault::kSilent);
  rig.run_to(400);
  EXPECT_TRUE(rig.logged("wheel not answering: 5 failed exchanges"));
  EXPECT_TRUE(rig.logged("wheel answering again"));
  EXPECT_FALSE(rig.link.link_lost());
}

TEST(WheelLink, RejectsUnsafeConfiguration) {
  MemoryChannel ch;
  WheelLinkConfig c;
  c.send_period = milliseconds(150);
  EXPECT_THROW(WheelLink(ch, c), std::invalid_argument);
  c = {};
  c.max_speed = 40.0;
  EXPECT_THROW(WheelLink(ch, c), std::invalid_argument);
}

}  // namespace
}  // namespace engrais::ezwheel
