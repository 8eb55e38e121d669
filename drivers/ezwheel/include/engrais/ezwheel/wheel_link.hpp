// One wheel's serial link: zero-order-hold velocity writes, status polling and the safety gate,
// driven by update(now) on a caller-supplied clock (the graph clock in the component, a synthetic
// one in tests). One exchange is in flight at a time: the wheel answers each request, echoing its
// session ID, before the next one is sent.
#pragma once

#include <chrono>
#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engrais/ezwheel/byte_channel.hpp"
#include "engrais/ezwheel/protocol.hpp"
#include "engrais/safety/watchdog.hpp"

namespace engrais::ezwheel {

using safety::Duration;
using safety::Time;

struct WheelLinkConfig {
  bool forward_is_clockwise = true;  // seen from the back of the wheel
  double max_speed = 1.0;            // m/s, commands are clamped to +-max_speed
  // The wheel stops by itself without a command for 100 ms; resending every 20 ms leaves room for
  // a lost frame or two.
  Duration send_period = std::chrono::milliseconds(20);
  Duration poll_period = std::chrono::milliseconds(250);
  Duration response_timeout = std::chrono::milliseconds(15);
  Duration heartbeat_timeout = std::chrono::milliseconds(500);
  Duration command_timeout = std::chrono::milliseconds(1000);
  int lost_after = 5;  // consecutive unanswered exchanges before the link is reported lost

  void validate() const;  // throws std::invalid_argument naming the field
};

// What one polling round learnt from the wheel.
struct WheelReading {
  Time stamp{};
  double speed = 0.0;        // m/s, signed, positive forward
  int battery_percent = -1;  // -1: not answered this round
  std::optional<WheelStructure> structure;
};

struct WheelLinkStats {
  std::uint64_t velocity_writes = 0;
  std::uint64_t reads = 0;
  std::uint64_t answered = 0;
  std::uint64_t error_responses = 0;
  std::uint64_t timeouts = 0;
  std::uint64_t wrong_session = 0;
  std::uint64_t bad_bytes = 0;  // framing, CRC or garbage drops
};

class WheelLink {
 public:
  WheelLink(ByteChannel& channel, WheelLinkConfig config);

  void on_command(Time now, double speed_mps);
  void on_heartbeat(Time now, const std::string& sender, bool emergency);
  void update(Time now);

  // The speed (m/s) the next velocity write will carry, after the safety gate and the clamp.
  double target(Time now) const;
  // Empty while the wheel may move.
  std::string stop_reason(Time now) const;
  // stop_reason without the figures that grow while the stop lasts; changes with the state only.
  std::string stop_cause(Time now) const;

  std::optional<WheelReading> take_reading() { return std::exchange(reading_, std::nullopt); }
  // Log lines (state changes and first failures), oldest first.
  std::vector<std::string> take_events() { return std::exchange(events_, {}); }
  const WheelLinkStats& stats() const { return stats_; }
  std::uint8_t session() const { return session_.current(); }
  bool link_lost() const { return lost_; }

 private:
  enum class Kind { kVelocity, kReadVelocity, kReadBattery, kReadStructure };
  struct Pending {
    Kind kind;
    std::uint8_t session;
    Time sent;
  };

  void receive(Time now);
  void complete(Time now, const Response& response);
  void fail(const std::string& why);
  void send(Time now, Kind kind);
  void finish_round_if_done(Time now);

  ByteChannel* channel_;
  WheelLinkConfig config_;
  safety::HeartbeatWatchdog heartbeat_;
  safety::CommandHold command_;
  safety::PeriodicSchedule send_schedule_;
  safety::PeriodicSchedule poll_schedule_;
  SessionCounter session_;
  FrameParser parser_;
  std::optional<Pending> pending_;
  std::deque<Kind> reads_;
  bool round_active_ = false;
  WheelReading round_;
  std::optional<Rotation> round_direction_;
  std::optional<double> round_speed_kmh_;
  std::optional<WheelReading> reading_;
  std::vector<std::string> events_;
  WheelLinkStats stats_;
  int consecutive_failures_ = 0;
  bool lost_ = false;
  std::string last_stop_cause_ = "not started";
};

}  // namespace engrais::ezwheel
