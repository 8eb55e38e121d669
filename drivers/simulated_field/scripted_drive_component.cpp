// engrais::ScriptedDrive: open-loop wheel commands from a CSV (t,left,right) or constant speeds,
// in place of the navigation, to exercise the simulated field (engrais-sim --script).
#include "engrais/components/conversions.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/sim/scripted_driver.hpp"

namespace engrais::drivers {

using composition::Context;

class ScriptedDriveComponent final : public composition::Component {
 public:
  explicit ScriptedDriveComponent(Context& context)
      : context_(context),
        publisher_(context.publisher<engrais_msgs::msg::WheelCommand>("wheel_command")) {
    const auto& p = context.parameters();
    const auto script = p.get<std::string>("script", "");
    try {
      driver_ = script.empty() ? sim::ScriptedDriver::constant(
                                     {p.get<double>("left", 0.0), p.get<double>("right", 0.0)})
                               : sim::ScriptedDriver::from_csv_file(script);
    } catch (const std::exception& e) {
      p.fail("script", e.what());
    }
    end_after_ = p.get<double>("end_after", 0.0);
    const double rate = p.get<double>("rate", 50.0);
    p.check(rate > 0, "rate", "must be positive (Hz)");
    context.timer(composition::from_seconds(1.0 / rate), [this] { tick(); });
  }

 private:
  void tick() {
    const double t = composition::to_seconds(context_.now());
    const sim::WheelSpeeds speeds = driver_.command_at(t);
    engrais_msgs::msg::WheelCommand command;
    command.header(components::make_header(context_.now(), "base_link"));
    command.left(speeds.left);
    command.right(speeds.right);
    publisher_.publish(std::move(command));
    if (end_after_ > 0 && t >= end_after_) context_.shutdown(0);
  }

  Context& context_;
  composition::Publisher<engrais_msgs::msg::WheelCommand> publisher_;
  sim::ScriptedDriver driver_ = sim::ScriptedDriver::constant({});
  double end_after_ = 0.0;
};

}  // namespace engrais::drivers

ENGRAIS_REGISTER_COMPONENT(
    engrais::drivers::ScriptedDriveComponent, "engrais::ScriptedDrive",
    "open-loop wheel commands from a CSV t,left,right (script) or constants (left, right)")
