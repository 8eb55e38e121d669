// engrais::Ps4Teleop: a PS4 controller through the Linux joystick API. The
// device is read without blocking from a timer; the mapping is documented in teleop_mapper.hpp.
// A controller that disappears releases the deadman at once and is reopened every second.
#include <memory>

#include "engrais/components/parameter_schema.hpp"
#include "engrais/teleop/devices.hpp"
#include "teleop_outputs.hpp"

namespace engrais::drivers {

using composition::Context;

namespace {

using composition::ParameterTable;
using composition::Range;

struct Ps4TeleopSettings {
  teleop::JoystickMapping mapping;
  teleop::Mode initial_mode = teleop::Mode::kManual;
  TeleopOutputSettings outputs;
  std::string device = "/dev/input/js0";
  double poll_period = 0.01;
  double publish_period = 0.05;
  double heartbeat_period = 0.02;
};

const ParameterTable<Ps4TeleopSettings>& ps4_table() {
  static const ParameterTable<Ps4TeleopSettings> t = [] {
    using S = Ps4TeleopSettings;
    using M = teleop::JoystickMapping;
    ParameterTable<S> t;
    // The Linux joystick API numbers at most 64 axes and buttons.
    const auto index = [&t](const char* key, int M::*member, const char* doc) {
      t.integer<int>(
          key, [member](S& s) -> int& { return s.mapping.*member; }, Range::closed(0, 63), "", doc);
    };
    index("axis_linear", &M::axis_linear, "stick axis of the linear speed (up: forward)");
    index("axis_angular", &M::axis_angular, "stick axis of the turn (right: turn right)");
    index("axis_dpad_x", &M::axis_dpad_x, "d-pad axis in place of axis_angular while pressed");
    index("axis_dpad_y", &M::axis_dpad_y, "d-pad axis in place of axis_linear while pressed");
    index("button_deadman", &M::button_deadman, "nothing moves unless it is held (L1)");
    index("button_mode", &M::button_mode, "toggles manual / automatic (Options)");
    index("button_emergency", &M::button_emergency, "latches an emergency (Circle)");
    index("button_release", &M::button_release, "releases it (Share)");
    t.number(
        "max_linear", [](S& s) -> double& { return s.mapping.max_linear; }, Range::above(0), "m/s",
        "at full stick");
    t.number(
        "max_angular", [](S& s) -> double& { return s.mapping.max_angular; }, Range::above(0),
        "rad/s", "at full stick");
    t.number(
        "deadzone", [](S& s) -> double& { return s.mapping.deadzone; }, Range::closed_open(0, 1),
        "", "share of the stick's travel that moves nothing");
    t.number(
        "dpad_fraction", [](S& s) -> double& { return s.mapping.dpad_fraction; },
        Range::open_closed(0, 1), "", "the d-pad drives at this share of full speed");
    t.validator([](const S& s) { s.mapping.validate(); }, "max_linear");
    add_initial_mode(t, &S::initial_mode);
    t.include(&S::outputs, teleop_outputs_table());
    t.text("device", &S::device, "the joystick device");
    t.seconds_number("poll_period", &S::poll_period, 0.1, "the device is read this often");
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

class Ps4TeleopComponent final : public composition::Component {
 public:
  explicit Ps4TeleopComponent(Context& context)
      : Ps4TeleopComponent(context, ps4_table().read(context.parameters())) {}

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
  Ps4TeleopComponent(Context& context, const Ps4TeleopSettings& settings)
      : context_(context),
        mapper_(settings.mapping, settings.initial_mode),
        outputs_(context, settings.outputs),
        device_(settings.device),
        poll_period_(settings.poll_period),
        publish_period_(settings.publish_period),
        heartbeat_period_(settings.heartbeat_period) {}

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
ENGRAIS_REGISTER_PARAMETER_TABLE("engrais::Ps4Teleop", engrais::drivers::ps4_table)
