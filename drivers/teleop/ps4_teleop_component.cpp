// engrais::Ps4Teleop: a PS4 controller through the Linux joystick API. The
// device is read without blocking from a timer; the mapping is documented in teleop_mapper.hpp.
// A controller that disappears releases the deadman at once and is reopened every second.
#include <memory>

#include "engrais/teleop/devices.hpp"
#include "teleop_outputs.hpp"

namespace engrais::drivers {

using composition::Context;
using composition::Parameters;

namespace {

teleop::JoystickMapping read_mapping(const Parameters& p) {
  teleop::JoystickMapping m;
  m.axis_linear = p.get<int>("axis_linear", m.axis_linear);
  m.axis_angular = p.get<int>("axis_angular", m.axis_angular);
  m.axis_dpad_x = p.get<int>("axis_dpad_x", m.axis_dpad_x);
  m.axis_dpad_y = p.get<int>("axis_dpad_y", m.axis_dpad_y);
  m.button_deadman = p.get<int>("button_deadman", m.button_deadman);
  m.button_mode = p.get<int>("button_mode", m.button_mode);
  m.button_emergency = p.get<int>("button_emergency", m.button_emergency);
  m.button_release = p.get<int>("button_release", m.button_release);
  m.max_linear = p.get<double>("max_linear", m.max_linear);
  m.max_angular = p.get<double>("max_angular", m.max_angular);
  m.deadzone = p.get<double>("deadzone", m.deadzone);
  m.dpad_fraction = p.get<double>("dpad_fraction", m.dpad_fraction);
  try {
    m.validate();
  } catch (const std::invalid_argument& e) {
    p.fail("max_linear", e.what());
  }
  return m;
}

}  // namespace

class Ps4TeleopComponent final : public composition::Component {
 public:
  explicit Ps4TeleopComponent(Context& context)
      : context_(context),
        mapper_(read_mapping(context.parameters()),
                read_mode(context.parameters(), "initial_mode")),
        outputs_(context) {
    const Parameters& p = context.parameters();
    device_ = p.get<std::string>("device", "/dev/input/js0");
    poll_period_ = p.get_seconds("poll_period", 0.01, 0.1);
    publish_period_ = p.get_seconds("publish_period", 0.05, 0.1);
    heartbeat_period_ = p.get_seconds("heartbeat_period", 0.02, 0.25);
  }

  void start() override {
    try {
      joystick_ = std::make_unique<teleop::LinuxJoystick>(device_);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(context_.origin() + ": component '" + context_.name() +
                               "': " + e.what());
    }
    timers_ = {
        context_.timer(composition::from_seconds(poll_period_), [this] { poll(); }),
        context_.timer(composition::from_seconds(publish_period_),
                       [this] { outputs_.publish(mapper_.state(), mapper_.take_mode_changed()); }),
        context_.timer(composition::from_seconds(heartbeat_period_), [this] { outputs_.beat(); })};
  }

  void stop() override {
    for (auto id : timers_) context_.cancel_timer(id);
    timers_.clear();
    joystick_.reset();
  }

 private:
  void poll() {
    const auto now = context_.now();
    if (!joystick_) {
      if (now < retry_at_) return;
      retry_at_ = now + std::chrono::seconds(1);
      try {
        joystick_ = std::make_unique<teleop::LinuxJoystick>(device_);
        context_.logger().info() << "controller back on " << device_;
      } catch (const std::runtime_error&) {
        return;
      }
    }
    try {
      for (const auto& e : joystick_->poll()) mapper_.on_event(e);
    } catch (const std::runtime_error& e) {
      context_.logger().warn() << e.what() << "; deadman released, retrying every second";
      mapper_.on_disconnect();
      joystick_.reset();
      retry_at_ = now + std::chrono::seconds(1);
    }
  }

  Context& context_;
  teleop::TeleopMapper mapper_;
  TeleopOutputs outputs_;
  std::string device_;
  double poll_period_ = 0.01;
  double publish_period_ = 0.05;
  double heartbeat_period_ = 0.02;
  std::unique_ptr<teleop::JoystickSource> joystick_;
  composition::Time retry_at_{};
  std::vector<composition::TimerQueue::Id> timers_;
};

}  // namespace engrais::drivers

ENGRAIS_REGISTER_COMPONENT(engrais::drivers::Ps4TeleopComponent, "engrais::Ps4Teleop",
                           "PS4 controller (/dev/input/jsN) -> TeleopCommand, DriveMode and a "
                           "heartbeat carrying a latched emergency")
