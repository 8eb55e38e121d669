// engrais::KeyboardTeleop: arrows move, space toggles the mode, 'e' latches an emergency, 'r'
// releases it, 'x'/'s' stop. The terminal is switched to raw input in start() and
// restored in stop(), in the destructor and at process exit.
#include <array>
#include <memory>

#include "engrais/teleop/devices.hpp"
#include "teleop_outputs.hpp"

namespace engrais::drivers {

using composition::Context;
using composition::Parameters;

namespace {

teleop::KeyboardMapping read_mapping(const Parameters& p) {
  teleop::KeyboardMapping m;
  m.linear = p.get<double>("linear_speed", m.linear);
  m.angular = p.get<double>("angular_speed", m.angular);
  m.hold = std::chrono::milliseconds(static_cast<int>(1000 * p.get_seconds("hold", 0.6, 5.0)));
  try {
    m.validate();
  } catch (const std::invalid_argument& e) {
    p.fail("linear_speed", e.what());
  }
  return m;
}

}  // namespace

class KeyboardTeleopComponent final : public composition::Component {
 public:
  explicit KeyboardTeleopComponent(Context& context)
      : context_(context),
        mapper_(read_mapping(context.parameters()),
                read_mode(context.parameters(), "initial_mode")),
        outputs_(context) {
    const Parameters& p = context.parameters();
    tty_ = p.get<std::string>("tty", "");
    poll_period_ = p.get_seconds("poll_period", 0.01, 0.1);
    publish_period_ = p.get_seconds("publish_period", 0.05, 0.1);
    heartbeat_period_ = p.get_seconds("heartbeat_period", 0.02, 0.25);
  }

  void start() override {
    try {
      terminal_ = std::make_unique<teleop::RawTerminal>(tty_);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(context_.origin() + ": component '" + context_.name() +
                               "': " + e.what());
    }
    context_.logger().info() << "keyboard teleop: arrows move, space toggles the mode, "
                                "e = emergency, r = release, x = stop";
    timers_ = {
        context_.timer(composition::from_seconds(poll_period_), [this] { poll(); }),
        context_.timer(composition::from_seconds(publish_period_),
                       [this] {
                         outputs_.publish(mapper_.state(context_.now()),
                                          mapper_.take_mode_changed());
                       }),
        context_.timer(composition::from_seconds(heartbeat_period_), [this] { outputs_.beat(); })};
  }

  void stop() override {
    for (auto id : timers_) context_.cancel_timer(id);
    timers_.clear();
    terminal_.reset();  // restores the terminal
  }

 private:
  void poll() {
    std::array<std::uint8_t, 64> buf;
    try {
      std::size_t n;
      while ((n = terminal_->read_available(buf)) > 0) {
        for (auto key : decoder_.feed(std::span(buf.data(), n)))
          mapper_.on_key(context_.now(), key);
      }
    } catch (const std::runtime_error& e) {
      context_.logger().warn() << e.what();
    }
  }

  Context& context_;
  teleop::KeyboardMapper mapper_;
  TeleopOutputs outputs_;
  teleop::KeyDecoder decoder_;
  std::string tty_;
  double poll_period_ = 0.01;
  double publish_period_ = 0.05;
  double heartbeat_period_ = 0.02;
  std::unique_ptr<teleop::RawTerminal> terminal_;
  std::vector<composition::TimerQueue::Id> timers_;
};

}  // namespace engrais::drivers

ENGRAIS_REGISTER_COMPONENT(engrais::drivers::KeyboardTeleopComponent, "engrais::KeyboardTeleop",
                           "keyboard in a terminal -> TeleopCommand, DriveMode and a heartbeat "
                           "carrying a latched emergency")
