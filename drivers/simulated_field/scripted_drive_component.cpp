// engrais::ScriptedDrive: open-loop wheel commands from a CSV (t,left,right) or constant speeds,
// in place of the navigation, to exercise the simulated field (engrais-sim --script).
#include "engrais/components/conversions.hpp"
#include "engrais/components/parameter_schema.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/parameter_table.hpp"
#include "engrais/drivers/simulation_type_names.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/sim/scripted_driver.hpp"

namespace engrais::drivers {

using composition::Context;

namespace {

struct ScriptedDriveSettings {
  std::string script;
  double left = 0.0;
  double right = 0.0;
  double end_after = 0.0;
  double rate = 50.0;
};

const composition::ParameterTable<ScriptedDriveSettings>& scripted_drive_table() {
  static const composition::ParameterTable<ScriptedDriveSettings> t = [] {
    using S = ScriptedDriveSettings;
    using composition::Range;
    composition::ParameterTable<S> t;
    t.text("script", &S::script,
           "CSV of t,left,right (s, m/s; t increasing): the command at each time (none: the "
           "constants left and right)");
    t.number("left", &S::left, Range::any(), "m/s", "left rim speed without a script");
    t.number("right", &S::right, Range::any(), "m/s", "right rim speed without a script");
    t.number("end_after", &S::end_after, Range::any(), "s",
             "the run ends at this time (0 or less: the drive never ends it)");
    t.number("rate", &S::rate, Range::above(0), "Hz", "a command this often");
    return t;
  }();
  return t;
}

}  // namespace

class ScriptedDriveComponent final : public composition::Component {
 public:
  explicit ScriptedDriveComponent(Context& context)
      : context_(context),
        publisher_(context.publisher<engrais_msgs::msg::WheelCommand>("wheel_command")) {
    const auto& p = context.parameters();
    const ScriptedDriveSettings settings = scripted_drive_table().read(p);
    try {
      driver_ = settings.script.empty()
                    ? sim::ScriptedDriver::constant({settings.left, settings.right})
                    : sim::ScriptedDriver::from_csv_file(settings.script);
    } catch (const std::exception& e) {
      p.fail("script", e.what());
    }
    end_after_ = settings.end_after;
    context.timer(composition::from_seconds(1.0 / settings.rate), [this] { tick(); });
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
    engrais::drivers::ScriptedDriveComponent, engrais::drivers::type_names::kScriptedDrive,
    "open-loop wheel commands from a CSV t,left,right (script) or constants (left, right)")
ENGRAIS_REGISTER_PARAMETER_TABLE(engrais::drivers::type_names::kScriptedDrive,
                                 engrais::drivers::scripted_drive_table)
