// engrais::FuzzyController: the lane-following fuzzy controller (fuzzylite engine from
// an FLL file): control inputs (ratio, angle) in, left/right rim speeds out, one answer per
// request with the request's stamp so that the FSM pairs them even across boards.
#include <cmath>
#include <limits>

#include "engrais/components/conversions.hpp"
#include "engrais/components/parameter_schema.hpp"
#include "engrais/components/type_names.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/data_path.hpp"
#include "engrais/composition/parameter_table.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/navigation/fuzzy_controller.hpp"

namespace engrais::components {

using composition::Context;
using composition::Parameters;

namespace {

using composition::ParameterTable;
using composition::Range;

const ParameterTable<navigation::FuzzyParams>& table() {
  static const ParameterTable<navigation::FuzzyParams> t = [] {
    using F = navigation::FuzzyParams;
    ParameterTable<F> t;
    // The default is a file of the data folder, which differs between the sources and an
    // install: the schema names it relative to that folder.
    t.custom(
        "fll",
        [](const Parameters& p, F& f) {
          f.fll_path = p.get<std::string>(
              "fll", composition::data_path("launch_cfg/fuzzy/engrais_controller.fll").string());
        },
        {"fll", "string", "launch_cfg/fuzzy/engrais_controller.fll (in the data folder)", "", "",
         "the fuzzylite engine (FLL file)"});
    t.number("max_speed", &F::max_speed, Range::above(0), "m/s",
             "rim speed that an engine output of 1 stands for");
    return t;
  }();
  return t;
}

}  // namespace

class FuzzyControllerComponent final : public composition::Component {
 public:
  explicit FuzzyControllerComponent(Context& context)
      : command_publisher_(context.publisher<engrais_msgs::msg::WheelCommand>("command")) {
    const Parameters& p = context.parameters();
    const navigation::FuzzyParams params = table().read(p);
    try {
      controller_ = std::make_unique<navigation::FuzzyController>(params);
    } catch (const std::exception& e) {
      p.fail("fll", e.what());
    }
    context.subscribe<engrais_msgs::msg::ControlInputs>(
        "inputs", [this](const std::shared_ptr<const engrais_msgs::msg::ControlInputs>& m) {
          on_inputs(*m);
        });
  }

 private:
  void on_inputs(const engrais_msgs::msg::ControlInputs& inputs) const {
    // No output (non-finite input, no rule fired) is answered with NaN speeds rather than not at
    // all, so the FSM holds the robot now instead of waiting for an answer.
    constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
    const auto command = controller_->command(inputs.ratio(), inputs.angle());
    engrais_msgs::msg::WheelCommand answer;
    answer.header(inputs.header());
    answer.left(command ? command->left : kNone);
    answer.right(command ? command->right : kNone);
    command_publisher_.publish(std::move(answer));
  }

  composition::Publisher<engrais_msgs::msg::WheelCommand> command_publisher_;
  std::unique_ptr<navigation::FuzzyController> controller_;
};

}  // namespace engrais::components

ENGRAIS_REGISTER_COMPONENT(engrais::components::FuzzyControllerComponent,
                           engrais::components::type_names::kFuzzyController,
                           "control inputs (ratio, angle) -> lane-following wheel command: the "
                           "fuzzylite engine of an FLL file")
ENGRAIS_REGISTER_PARAMETER_TABLE(engrais::components::type_names::kFuzzyController,
                                 engrais::components::table)
