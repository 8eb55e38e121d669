// engrais::MotorBridge: one Ez-Wheel on a serial port (seed 6.2/6.3). Takes the wheel's share of
// /wheels/command, holds it (zero-order hold) and resends it every 20 ms, stops the wheel when the
// heartbeat is silent or in emergency or the command is stale, and publishes the wheel's status.
#include <cmath>
#include <memory>

#include "engrais/components/conversions.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/repeat_limited_log.hpp"
#include "engrais/ezwheel/wheel_link.hpp"

namespace engrais::drivers {

using composition::Context;
using composition::Parameters;

namespace {

safety::Duration seconds_param(const Parameters& p, const char* key, safety::Duration fallback) {
  return composition::from_seconds(
      p.get_seconds(key, std::chrono::duration<double>(fallback).count()));
}

ezwheel::WheelLinkConfig read_config(const Parameters& p) {
  ezwheel::WheelLinkConfig c;
  c.forward_is_clockwise = p.require<bool>("forward_is_clockwise");
  c.max_speed = p.get<double>("max_speed", c.max_speed);
  c.send_period = seconds_param(p, "send_period", c.send_period);
  c.poll_period = seconds_param(p, "poll_period", c.poll_period);
  c.response_timeout = seconds_param(p, "response_timeout", c.response_timeout);
  c.heartbeat_timeout = seconds_param(p, "heartbeat_timeout", c.heartbeat_timeout);
  c.command_timeout = seconds_param(p, "command_timeout", c.command_timeout);
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    p.fail("max_speed", e.what());
  }
  return c;
}

}  // namespace

class MotorBridgeComponent final : public composition::Component {
 public:
  explicit MotorBridgeComponent(Context& context)
      : context_(context), config_(read_config(context.parameters())) {
    const Parameters& p = context.parameters();
    wheel_ = p.require<std::string>("wheel");
    p.check(wheel_ == "left" || wheel_ == "right", "wheel", "must be 'left' or 'right'");
    device_ = p.get<std::string>("device", "/dev/ttyUSB0");
    baud_ = p.get<int>("baud", 115200);
    p.check(ezwheel::is_supported_baud(baud_), "baud", "unsupported baud rate");
    frame_id_ = p.get<std::string>("frame_id", wheel_ + "_wheel");
    io_period_ = seconds_param(p, "io_period", std::chrono::milliseconds(5));
    p.check(io_period_ <= config_.response_timeout, "io_period",
            "must not exceed response_timeout");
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
    try {
      channel_ = std::make_unique<ezwheel::PosixSerial>(device_, baud_);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(context_.origin() + ": component '" + context_.name() + "' (" +
                               wheel_ + " wheel): " + e.what());
    }
    link_ = std::make_unique<ezwheel::WheelLink>(*channel_, config_);
    timer_ = context_.timer(io_period_, [this] { tick(); });
    context_.logger().info() << wheel_ << " wheel on " << device_ << " at " << baud_ << " baud";
  }

  void stop() override {
    if (!link_) return;
    context_.cancel_timer(timer_);
    try {  // leave the wheel at rest rather than at its last speed until its own 100 ms timeout
      channel_->write(ezwheel::make_velocity_request(link_->session(), 0.0, true));
    } catch (const std::runtime_error& e) {
      context_.logger().warn() << "could not send the final stop: " << e.what();
    }
    link_.reset();
    channel_.reset();
  }

 private:
  void tick() {
    const auto now = context_.now();
    try {
      link_->update(now);
    } catch (const std::runtime_error& e) {
      context_.logger().error() << e.what();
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
    // Wheel structure data 1..3; data 4 was unreliable on the robot (seed 6.3) and is left out.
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
