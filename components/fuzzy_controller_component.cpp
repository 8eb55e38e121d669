// engrais::FuzzyController: the lane-following fuzzy controller (fuzzylite engine from
// an FLL file): control inputs (ratio, angle) in, left/right rim speeds out, one answer per
// request with the request's stamp so that the FSM pairs them even across boards.
#include <cmath>
#include <limits>

#include "engrais/components/conversions.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/data_path.hpp"
#include "engrais/navigation/fuzzy_controller.hpp"

namespace engrais::components {

using composition::Context;
using composition::Parameters;

class FuzzyControllerComponent final : public composition::Component {
 public:
  explicit FuzzyControllerComponent(Context& context)
      : command_publisher_(context.publisher<engrais_msgs::msg::WheelCommand>("command")) {
    const Parameters& p = context.parameters();
    navigation::FuzzyParams params;
    params.fll_path = p.get<std::string>(
        "fll", composition::data_path("launch_cfg/fuzzy/engrais_controller.fll").string());
    params.max_speed = p.get<double>("max_speed", params.max_speed);
    p.check(params.max_speed > 0, "max_speed", "must be positive (m/s)");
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
                           "engrais::FuzzyController",
                           "control inputs (ratio, angle) -> lane-following wheel command: the "
                           "fuzzylite engine of an FLL file")
