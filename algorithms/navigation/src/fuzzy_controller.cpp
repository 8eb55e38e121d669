#include "engrais/navigation/fuzzy_controller.hpp"

#include <fl/Headers.h>
#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

namespace engrais::navigation {

namespace {

std::unique_ptr<fl::Engine> import_fll(const std::string& text_or_path, bool is_file) {
  // fuzzylite builds its process-wide factories (fl::FactoryManager) on first use, and every
  // importer reads them: one import at a time keeps engines built on parallel threads
  // (engrais-bench runs) from racing on that first use.
  static std::mutex import_mutex;
  const std::lock_guard lock(import_mutex);
  try {
    fl::FllImporter importer;
    return std::unique_ptr<fl::Engine>(is_file ? importer.fromFile(text_or_path)
                                               : importer.fromString(text_or_path));
  } catch (const std::exception& e) {
    throw std::runtime_error("fuzzy controller: cannot load FLL " +
                             (is_file ? text_or_path : std::string("<string>")) + ": " + e.what());
  }
}

}  // namespace

FuzzyController::FuzzyController(std::unique_ptr<fl::Engine> engine, double max_speed,
                                 const std::string& where)
    : engine_(std::move(engine)), max_speed_(max_speed) {
  if (!engine_) throw std::runtime_error("fuzzy controller: empty engine from " + where);
  if (!(max_speed > 0.0) || !std::isfinite(max_speed))
    throw std::invalid_argument("fuzzy controller: max_speed must be > 0 (" + where + ")");
  for (const char* name : {"ratio", "angle"})
    if (!engine_->hasInputVariable(name))
      throw std::runtime_error(std::string("fuzzy controller: input '") + name + "' missing in " +
                               where);
  for (const char* name : {"leftWheel", "rightWheel"})
    if (!engine_->hasOutputVariable(name))
      throw std::runtime_error(std::string("fuzzy controller: output '") + name + "' missing in " +
                               where);
  std::string status;
  if (!engine_->isReady(&status))
    throw std::runtime_error("fuzzy controller: engine from " + where + " not ready: " + status);
}

FuzzyController FuzzyController::from_file(const std::string& path, double max_speed) {
  return FuzzyController(import_fll(path, true), max_speed, path);
}

FuzzyController FuzzyController::from_string(const std::string& fll, double max_speed) {
  return FuzzyController(import_fll(fll, false), max_speed, "<string>");
}

FuzzyController::FuzzyController(const FuzzyParams& params)
    : FuzzyController(from_file(params.fll_path, params.max_speed)) {}

FuzzyController::FuzzyController(FuzzyController&&) noexcept = default;
FuzzyController& FuzzyController::operator=(FuzzyController&&) noexcept = default;
FuzzyController::FuzzyController(const FuzzyController& other)
    : engine_(other.engine_ ? other.engine_->clone() : nullptr), max_speed_(other.max_speed_) {}
FuzzyController& FuzzyController::operator=(const FuzzyController& other) {
  if (this != &other) *this = FuzzyController(other);
  return *this;
}
FuzzyController::~FuzzyController() = default;

std::optional<FuzzyOutput> FuzzyController::evaluate(double ratio, double angle) const {
  if (!std::isfinite(ratio) || !std::isfinite(angle)) return std::nullopt;
  fl::InputVariable* r = engine_->getInputVariable("ratio");
  fl::InputVariable* a = engine_->getInputVariable("angle");
  r->setValue(std::clamp(ratio, r->getMinimum(), r->getMaximum()));
  a->setValue(std::clamp(angle, a->getMinimum(), a->getMaximum()));
  engine_->process();
  const double left = engine_->getOutputVariable("leftWheel")->getValue();
  const double right = engine_->getOutputVariable("rightWheel")->getValue();
  if (!std::isfinite(left) || !std::isfinite(right)) return std::nullopt;
  return FuzzyOutput{left, right};
}

std::optional<WheelCommand> FuzzyController::command(double ratio, double angle) const {
  const auto out = evaluate(ratio, angle);
  if (!out) return std::nullopt;
  return WheelCommand{out->left * max_speed_, out->right * max_speed_};
}

}  // namespace engrais::navigation
