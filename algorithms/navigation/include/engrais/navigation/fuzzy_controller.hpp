// Lane-following fuzzy controller: a fuzzylite engine loaded from an FLL file, with inputs
// `ratio` and `angle` and outputs `leftWheel` and `rightWheel` in [-1, 1].
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "engrais/navigation/types.hpp"

namespace fl {
class Engine;
}

namespace engrais::navigation {

struct FuzzyParams {
  std::string fll_path;  // e.g. launch_cfg/fuzzy/engrais_controller.fll
  // Rim speed that an engine output of 1 stands for. The original published the raw output as
  // a joint velocity in rad/s on 0.22 m wheels, so 0.22 m/s reproduces its behaviour.
  double max_speed = 0.22;
};

// Unitless engine outputs.
struct FuzzyOutput {
  double left = 0.0;
  double right = 0.0;
};

class FuzzyController {
 public:
  // Throws std::runtime_error naming the file when it cannot be read or lacks the variables.
  static FuzzyController from_file(const std::string& path, double max_speed = 0.22);
  static FuzzyController from_string(const std::string& fll, double max_speed = 0.22);
  explicit FuzzyController(const FuzzyParams& params);

  FuzzyController(FuzzyController&&) noexcept;
  FuzzyController& operator=(FuzzyController&&) noexcept;
  FuzzyController(const FuzzyController& other);
  FuzzyController& operator=(const FuzzyController& other);
  ~FuzzyController();

  // Raw engine outputs. Inputs are clamped to the variables' ranges. nullopt when an input is
  // not finite or no rule fired (the engine's NaN default), so a NaN never reaches a wheel.
  std::optional<FuzzyOutput> evaluate(double ratio, double angle) const;

  // evaluate() scaled to rim speeds (m/s).
  std::optional<WheelCommand> command(double ratio, double angle) const;

  double max_speed() const { return max_speed_; }

 private:
  FuzzyController(std::unique_ptr<fl::Engine> engine, double max_speed, const std::string& where);

  std::unique_ptr<fl::Engine> engine_;
  double max_speed_ = 0.22;
};

}  // namespace engrais::navigation
