// engrais::TeleopMixer: chooses who drives the wheels. Manual mode: the teleop set point (linear,
// angular) becomes rim speeds for a differential drive of track 0.55 m, and only while the
// deadman is held. Automatic mode: the navigation's wheel command passes through. A teleop
// emergency forces zeros in both modes; every mode change sends one zero command first.
#include <cmath>

#include "engrais/components/conversions.hpp"
#include "engrais/components/parameter_schema.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/robot_values.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/teleop/teleop_mapper.hpp"
#include "teleop_outputs.hpp"

namespace engrais::drivers {

using composition::Context;
using engrais_msgs::msg::DriveMode;
using engrais_msgs::msg::TeleopCommand;
using engrais_msgs::msg::WheelCommand;

namespace {

struct TeleopMixerSettings {
  double track = 0.55;
  double max_wheel_speed = 0.7;
  teleop::Mode initial_mode = teleop::Mode::kManual;
};

const composition::ParameterTable<TeleopMixerSettings>& mixer_table() {
  static const composition::ParameterTable<TeleopMixerSettings> t = [] {
    using S = TeleopMixerSettings;
    using composition::Range;
    composition::ParameterTable<S> t;
    t.number("track", &S::track, Range::above(0), "m",
             "wheel centre to wheel centre, for mixing the manual set point");
    t.number("max_wheel_speed", &S::max_wheel_speed, Range::above(0), "m/s",
             "manual rim speeds are scaled down together to at most this");
    add_initial_mode(t, &S::initial_mode);
    return t;
  }();
  return t;
}

}  // namespace

class TeleopMixerComponent final : public composition::Component {
 public:
  explicit TeleopMixerComponent(Context& context) : context_(context) {
    const TeleopMixerSettings settings = mixer_table().read(context.parameters());
    track_ = settings.track;
    max_wheel_speed_ = settings.max_wheel_speed;
    mode_ = settings.initial_mode;
    out_ = context.publisher<WheelCommand>("command");
    context.subscribe<TeleopCommand>(
        "teleop", [this](const std::shared_ptr<const TeleopCommand>& m) {
          emergency_ = m->emergency();
          if (mode_ != teleop::Mode::kManual && !emergency_) return;
          const bool move = m->deadman() && !emergency_;
          const auto w = move ? teleop::mix(m->linear(), m->angular(), track_, max_wheel_speed_)
                              : teleop::WheelSpeeds{};
          send(w.left, w.right);
        });
    context.subscribe<WheelCommand>("auto_command",
                                    [this](const std::shared_ptr<const WheelCommand>& m) {
                                      if (mode_ != teleop::Mode::kAutomatic || emergency_) return;
                                      out_.publish(m);  // passed through untouched, header included
                                    });
    context.subscribe<DriveMode>("mode", [this](const std::shared_ptr<const DriveMode>& m) {
      const auto mode =
          m->mode() == drive_mode::AUTOMATIC ? teleop::Mode::kAutomatic : teleop::Mode::kManual;
      if (mode == mode_) return;
      mode_ = mode;
      send(0.0, 0.0);
      context_.logger().info() << "wheels now driven by "
                               << (mode_ == teleop::Mode::kManual ? "teleop" : "navigation");
    });
  }

 private:
  void send(double left, double right) {
    WheelCommand c;
    c.header(components::make_header(context_.now(), "base_link"));
    c.left(left);
    c.right(right);
    out_.publish(std::move(c));
  }

  Context& context_;
  double track_ = 0.55;
  double max_wheel_speed_ = 0.7;
  teleop::Mode mode_ = teleop::Mode::kManual;
  bool emergency_ = false;
  composition::Publisher<WheelCommand> out_;
};

}  // namespace engrais::drivers

ENGRAIS_REGISTER_COMPONENT(engrais::drivers::TeleopMixerComponent, "engrais::TeleopMixer",
                           "manual: TeleopCommand -> WheelCommand (track 0.55 m); automatic: "
                           "navigation WheelCommand passed through")
ENGRAIS_REGISTER_PARAMETER_TABLE("engrais::TeleopMixer", engrais::drivers::mixer_table)
// Manual set points are mixed for the robot's track.
ENGRAIS_REGISTER_ROBOT_VALUES("engrais::TeleopMixer",
                              std::vector<engrais::composition::RobotValue>{{"track", "track"}})
