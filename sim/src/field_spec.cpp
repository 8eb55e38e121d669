#include <charconv>
#include <cstdint>
#include <random>
#include <string>

#include "engrais/sim/field.hpp"
#include "engrais/sim/field_family.hpp"
#include "engrais/sim/field_generator.hpp"

namespace engrais::sim {
namespace {

constexpr std::string_view kGeneratedPrefix = "generated:";

[[noreturn]] void bad_spec(std::string_view spec, const std::string& what) {
  throw FieldError(
      std::string(spec) + ":0: " + what +
      " (expected generated:engrais1..engrais4[:SEED] or generated:family[:SEED], e.g. "
      "generated:engrais3:7)");
}

}  // namespace

bool is_generated_field_spec(std::string_view spec) {
  return spec.starts_with(kGeneratedPrefix);
}

Field generated_field(std::string_view spec) {
  if (!is_generated_field_spec(spec)) bad_spec(spec, "not a generated field");
  std::string_view rest = spec.substr(kGeneratedPrefix.size());
  const auto colon = rest.find(':');
  const std::string_view rule = rest.substr(0, colon);
  std::uint64_t seed = 1;
  if (colon != std::string_view::npos) {
    const std::string_view digits = rest.substr(colon + 1);
    const char* end = digits.data() + digits.size();
    const auto [ptr, ec] = std::from_chars(digits.data(), end, seed);
    if (digits.empty() || ec != std::errc{} || ptr != end) {
      bad_spec(spec, "seed '" + std::string(digits) + "' is not a non-negative integer");
    }
  }
  if (rule == "family") {
    try {
      return family_field(seed);
    } catch (const std::exception& e) {
      bad_spec(spec, e.what());
    }
  }
  int which = 0;
  for (int k = 1; k <= 4; ++k) {
    if (rule == "engrais" + std::to_string(k)) which = k;
  }
  if (which == 0) bad_spec(spec, "unknown generation rule '" + std::string(rule) + "'");

  FieldGeneratorParams params = paper_generator_params(which);
  // Its own name, so that tables and plots never mistake it for the paper field.
  params.name = std::string(rule) + "-gen" + std::to_string(seed);
  std::mt19937_64 rng(seed);
  try {
    return generate_field(params, rng);
  } catch (const std::exception& e) {
    bad_spec(spec, e.what());
  }
}

}  // namespace engrais::sim
