// engrais::KeyboardTeleop: arrows move, space toggles the mode, 'e' latches an emergency, 'r'
// releases it, 'x'/'s' stop. The terminal is switched to raw input in start() and
// restored in stop(), in the destructor and at process exit.
#include <array>
#include <memory>

#include "engrais/components/parameter_schema.hpp"
#include "engrais/teleop/devices.hpp"
#include "teleop_outputs.hpp"

namespace engrais::drivers {

using composition::Context;

namespace {

using composition::ParameterTable;
using composition::Range;

struct KeyboardTeleopSettings {
  teleop::KeyboardMapping mapping;
  teleop::Mode initial_mode = teleop::Mode::kManual;
  TeleopOutputSettings outputs;
  std::string tty;  // empty: the process's terminal
  double poll_period = 0.01;
  double publish_period = 0.05;
  double heartbeat_period = 0.02;
};

const ParameterTable<KeyboardTeleopSettings>& keyboard_table() {
  static const ParameterTable<KeyboardTeleopSettings> t = [] {
    using S = KeyboardTeleopSettings;
    ParameterTable<S> t;
    t.number(
        "linear_speed", [](S& s) -> double& { return s.mapping.linear; }, Range::above(0), "m/s",
        "while an up/down arrow is held");
    t.number(
        "angular_speed", [](S& s) -> double& { return s.mapping.angular; }, Range::above(0),
        "rad/s", "while a left/right arrow is held");
    // Terminals send no key release: the hold outlasts the key repeat's delay.
    t.seconds<std::chrono::milliseconds>(
        "hold", [](S& s) -> std::chrono::milliseconds& { return s.mapping.hold; }, 5.0,
        "motion stops when the key repeat stops for this long");
    t.validator([](const S& s) { s.mapping.validate(); }, "linear_speed");
    add_initial_mode(t, &S::initial_mode);
    t.include(&S::outputs, teleop_outputs_table());
    t.custom(
        "tty",
        [](const composition::Parameters& p, S& s) { s.tty = p.get<std::string>("tty", ""); },
        {"tty", "string", "", "", "", "the terminal to read"},
        [](const S& s) { return s.tty.empty() ? "the process's terminal" : "'" + s.tty + "'"; });
    t.seconds_number("poll_period", &S::poll_period, 0.1, "the terminal is read this often");
    t.seconds_number("publish_period", &S::publish_period, 0.1,
                     "the set point is published this often");
    // At most 0.25 s: the watchdogs stop the robot after 0.5 s of silence.
    t.seconds_number("heartbeat_period", &S::heartbeat_period, 0.25,
                     "its heartbeat this often (with heartbeat)");
    return t;
  }();
  return t;
}

}  // namespace

class KeyboardTeleopComponent final : public composition::Component {
 public:
  explicit KeyboardTeleopComponent(Context& context)
      : KeyboardTeleopComponent(context, keyboard_table().read(context.parameters())) {}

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
  KeyboardTeleopComponent(Context& context, const KeyboardTeleopSettings& settings)
      : context_(context),
        mapper_(settings.mapping, settings.initial_mode),
        outputs_(context, settings.outputs),
        tty_(settings.tty),
        poll_period_(settings.poll_period),
        publish_period_(settings.publish_period),
        heartbeat_period_(settings.heartbeat_period) {}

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
ENGRAIS_REGISTER_PARAMETER_TABLE("engrais::KeyboardTeleop", engrais::drivers::keyboard_table)
