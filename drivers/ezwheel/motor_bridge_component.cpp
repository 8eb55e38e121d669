// engrais::MotorBridge: one Ez-Wheel on a serial port. Takes the wheel's share of
// /wheels/command, holds it (zero-order hold) and resends it every 20 ms, stops the wheel when the
// heartbeat is silent or in emergency or the command is stale, and publishes the wheel's status.
// A serial port that is absent at start (a board boots before its USB adapter) or fails later is
// reopened without ending the host, first after reopen_period, then twice as long each time up to
// reopen_max_period; meanwhile no command reaches the wheel, which stops by its own timeout.
#include <algorithm>
#include <cmath>
#include <memory>

#include "engrais/components/conversions.hpp"
#include "engrais/components/parameter_schema.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/parameter_table.hpp"
#include "engrais/composition/repeat_limited_log.hpp"
#include "engrais/ezwheel/wheel_link.hpp"
#include "engrais/msgs/engrais_msgs.hpp"

namespace engrais::drivers {

using composition::Context;
using composition::Parameters;

namespace {

using composition::ParameterTable;
using composition::Range;
using safety::Duration;

struct BridgeSettings {
  ezwheel::WheelLinkConfig link;
  std::string wheel;
  std::string device = "/dev/ttyUSB0";
  int baud = 115200;
  std::string frame_id;  // default: WHEEL_wheel
  Duration io_period = std::chrono::milliseconds(5);
  double reopen_period = 1.0;
  double reopen_max_period = 8.0;
};

ParameterTable<ezwheel::WheelLinkConfig> link_table() {
  using L = ezwheel::WheelLinkConfig;
  ParameterTable<L> t;
  t.flag("forward_is_clockwise", &L::forward_is_clockwise,
         "the wheel turns clockwise (seen from its back) to drive forward");
  t.required();
  t.number("max_speed", &L::max_speed, Range::open_closed(0, 28.4), "m/s",
           "commands are clamped to +-max_speed (the protocol's 10-bit 0.1 km/h field)");
  t.seconds<Duration>("send_period", &L::send_period, 0.1,
                      "the command is resent this often (the wheel stops after 0.1 s without)");
  t.seconds<Duration>("poll_period", &L::poll_period, 1e9, "the wheel's status is read this often");
  t.seconds<Duration>("response_timeout", &L::response_timeout, 1e9,
                      "an exchange unanswered for this long is lost (less than send_period)");
  t.seconds<Duration>("heartbeat_timeout", &L::heartbeat_timeout, 1e9,
                      "the wheel stops when central's heartbeat is silent this long");
  t.seconds<Duration>("command_timeout", &L::command_timeout, 1e9,
                      "the wheel stops when the command is this old");
  t.integer<int>("lost_after", &L::lost_after, Range::at_least(1), "exchanges",
                 "consecutive unanswered exchanges before the link is reported lost");
  // The cross-field rules (response_timeout < send_period, the max_speed field) are the link's.
  t.validator([](const L& c) { c.validate(); }, "max_speed");
  return t;
}

const ParameterTable<BridgeSettings>& table() {
  static const ParameterTable<BridgeSettings> t = [] {
    using B = BridgeSettings;
    ParameterTable<B> t;
    t.include<ezwheel::WheelLinkConfig>(&B::link, link_table());
    t.choice<std::string>("wheel", &B::wheel, {{"left", "left"}, {"right", "right"}},
                          "which wheel of /wheels/command this bridge drives");
    t.required();
    t.text("device", &B::device, "the serial port");
    t.integer<int>("baud", &B::baud, Range::any(), "baud", "the serial port's baud rate");
    t.rule(
        "baud", [](const B& b) { return ezwheel::is_supported_baud(b.baud); },
        "unsupported baud rate");
    t.custom(
        "frame_id",
        [](const Parameters& p, B& b) { b.frame_id = p.get<std::string>("frame_id", ""); },
        {"frame_id", "string", "", "", "", "frame of the published status"},
        [](const B& b) {
          return b.frame_id.empty() ? "WHEEL_wheel (left_wheel, right_wheel)"
                                    : "'" + b.frame_id + "'";
        });
    t.seconds<Duration>("io_period", &B::io_period, 1e9,
                        "the serial port is served this often (at most response_timeout)");
    t.custom(
        "reopen_period",
        [](const Parameters& p, B& b) {
          b.reopen_period = p.get_seconds("reopen_period", b.reopen_period, 3600.0);
        },
        {"reopen_period", "seconds", "", "(0, 3600]", "s",
         "a missing or failed port is reopened first after this, then twice as long each time"},
        [](const B& b) { return composition::format_number(b.reopen_period); });
    t.custom(
        "reopen_max_period",
        [](const Parameters& p, B& b) {
          b.reopen_max_period = p.get_seconds("reopen_max_period", b.reopen_max_period, 3600.0);
        },
        {"reopen_max_period", "seconds", "", "(0, 3600]", "s",
         "up to this period (at least reopen_period)"},
        [](const B& b) { return composition::format_number(b.reopen_max_period); });
    t.rule(
        "reopen_max_period", [](const B& b) { return b.reopen_max_period >= b.reopen_period; },
        "must be at least reopen_period");
    t.rule(
        "io_period", [](const B& b) { return b.io_period <= b.link.response_timeout; },
        "must not exceed response_timeout");
    return t;
  }();
  return t;
}

}  // namespace

class MotorBridgeComponent final : public composition::Component {
 public:
  explicit MotorBridgeComponent(Context& context) : context_(context) {
    const BridgeSettings settings = table().read(context.parameters());
    config_ = settings.link;
    wheel_ = settings.wheel;
    device_ = settings.device;
    baud_ = settings.baud;
    frame_id_ = settings.frame_id.empty() ? wheel_ + "_wheel" : settings.frame_id;
    io_period_ = settings.io_period;
    reopen_period_ = settings.reopen_period;
    reopen_max_period_ = settings.reopen_max_period;
    status_ = context.publisher<engrais_msgs::msg::WheelStatus>("status");
    context.subscribe<engrais_msgs::msg::WheelCommand>(
        "command", [this](const std::shared_ptr<const engrais_msgs::msg::WheelCommand>& m) {
          if (link_) link_->on_command(context_.now(), wheel_ == "left" ? m->left() : m->right());
        });
    context.subscribe<engrais_msgs::msg::Heartbeat>(
        "heartbeat", [this](const std::shared_ptr<const engrais_msgs::msg::Heartbeat>& m) {
          if (link_) link_->on_heartbeat(context_.now(), m->sender(), m->emergency());
        });
  }

  void start() override {
    retry_delay_ = reopen_period_;
    open(context_.now());
    timer_ = context_.timer(io_period_, [this] { tick(); });
  }

  void stop() override {
    context_.cancel_timer(timer_);
    if (!link_) return;
    try {  // leave the wheel at rest rather than at its last speed until its own 100 ms timeout
      channel_->write(ezwheel::make_velocity_request(link_->session(), 0.0, true));
    } catch (const std::runtime_error& e) {
      context_.logger().warn() << "could not send the final stop: " << e.what();
    }
    link_.reset();
    channel_.reset();
  }

 private:
  // Opens the port and starts a session; on failure schedules the next attempt. The first failure
  // of a run is a warning, then a reminder every tenth, so that an absent port does not flood.
  void open(composition::Time now) {
    try {
      channel_ = std::make_unique<ezwheel::PosixSerial>(device_, baud_);
    } catch (const std::runtime_error& e) {
      closed(now, std::string("cannot open the serial port: ") + e.what(), false);
      return;
    }
    link_ = std::make_unique<ezwheel::WheelLink>(*channel_, config_);
    context_.logger().info() << wheel_ << " wheel on " << device_ << " at " << baud_ << " baud"
                             << (failures_ > 0
                                     ? " after " + std::to_string(failures_) + " failed attempts"
                                     : std::string());
    failures_ = 0;
    retry_delay_ = reopen_period_;
  }

  void closed(composition::Time now, const std::string& why, bool was_open) {
    link_.reset();
    channel_.reset();
    ++failures_;
    if (was_open || failures_ == 1) {
      context_.logger().warn() << wheel_ << " wheel " << (was_open ? "lost" : "unavailable") << ": "
                               << why << "; retrying in " << retry_delay_
                               << " s, then backing off to every " << reopen_max_period_ << " s";
    } else if (failures_ % 10 == 0) {
      context_.logger().warn() << wheel_ << " wheel still unavailable after " << failures_
                               << " attempts: " << why;
    }
    next_open_ = now + composition::from_seconds(retry_delay_);
    retry_delay_ = std::min(2 * retry_delay_, reopen_max_period_);
  }

  void tick() {
    const auto now = context_.now();
    if (!link_) {
      if (now >= next_open_) open(now);
      if (!link_) return;
    }
    try {
      link_->update(now);
    } catch (const std::runtime_error& e) {
      // Only the serial port throws here (the protocol's own failures are events): the adapter
      // is gone or broken, so it is closed and reopened.
      closed(now, e.what(), true);
      return;
    }
    for (const auto& line : link_->take_events()) repeats_.warn(wheel_ + ": " + line);
    repeats_.flush();
    if (auto r = link_->take_reading()) publish(*r);
  }

  void publish(const ezwheel::WheelReading& r) {
    engrais_msgs::msg::WheelStatus m;
    m.header(components::make_header(r.stamp, frame_id_));
    m.wheel(wheel_);
    m.speed(r.speed);
    // The Ez-Wheel reports a percentage, not volts.
    m.battery_voltage(std::nan(""));
    m.battery_percent(r.battery_percent < 0 ? std::nan("")
                                            : static_cast<double>(r.battery_percent));
    // Wheel structure data 1..3; data 4 was unreliable on the robot and is left out.
    m.status_bits(r.structure ? (r.structure->raw & 0x00FFFFFFu) : 0u);
    status_.publish(std::move(m));
  }

  Context& context_;
  ezwheel::WheelLinkConfig config_;
  std::string wheel_;
  std::string device_;
  int baud_ = 115200;
  std::string frame_id_;
  safety::Duration io_period_{};
  double reopen_period_ = 1.0;
  double reopen_max_period_ = 8.0;
  double retry_delay_ = 1.0;
  std::uint64_t failures_ = 0;  // since the port was last opened
  composition::Time next_open_{};
  composition::Publisher<engrais_msgs::msg::WheelStatus> status_;
  std::unique_ptr<ezwheel::ByteChannel> channel_;
  std::unique_ptr<ezwheel::WheelLink> link_;
  composition::TimerQueue::Id timer_{};
  // A noisy line (bad frames, a wheel that stops answering) repeats at every 5 ms tick.
  composition::RepeatLimitedLog repeats_{context_.logger(), context_.clock()};
};

}  // namespace engrais::drivers

ENGRAIS_REGISTER_COMPONENT(engrais::drivers::MotorBridgeComponent, "engrais::MotorBridge",
                           "one Ez-Wheel over serial: /wheels/command (zero-order hold, 20 ms) "
                           "gated by the heartbeat -> wheel; wheel status out")
ENGRAIS_REGISTER_PARAMETER_TABLE("engrais::MotorBridge", engrais::drivers::table)
