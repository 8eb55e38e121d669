// Components' health in the manner of ROS's diagnostic_msgs: each component that reports puts its
// statuses (level, name, message, key/values) in a DiagnosticArray on its `diagnostics` output
// every `diagnostics_period` seconds (0, the default: it reports nothing).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "engrais/components/conversions.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/parameter_table.hpp"
#include "engrais/msgs/diagnostic_msgs.hpp"

namespace engrais::components {

namespace diagnostic_level = diagnostic_msgs::msg::DiagnosticStatus_Constants;

struct Diagnostic {
  std::uint8_t level = diagnostic_level::OK;
  std::string name;  // "<component>: <what>", as ROS's aggregators group them
  std::string message;
  std::vector<std::pair<std::string, std::string>> values;

  Diagnostic& add(std::string key, std::string value) {
    values.emplace_back(std::move(key), std::move(value));
    return *this;
  }
};

inline const char* level_name(std::uint8_t level) {
  switch (level) {
    case diagnostic_level::OK:
      return "OK";
    case diagnostic_level::WARN:
      return "WARN";
    case diagnostic_level::ERROR:
      return "ERROR";
    default:
      return "STALE";
  }
}

inline diagnostic_msgs::msg::DiagnosticArray to_message(composition::Time now,
                                                        const std::vector<Diagnostic>& statuses,
                                                        const std::string& hardware_id) {
  diagnostic_msgs::msg::DiagnosticArray array;
  array.header(make_header(now, ""));
  for (const Diagnostic& d : statuses) {
    diagnostic_msgs::msg::DiagnosticStatus s;
    s.level(d.level);
    s.name(d.name);
    s.message(d.message);
    s.hardware_id(hardware_id);
    for (const auto& [k, v] : d.values) {
      diagnostic_msgs::msg::KeyValue kv;
      kv.key(k);
      kv.value(v);
      s.values().push_back(kv);
    }
    array.status().push_back(std::move(s));
  }
  return array;
}

// The keys report_diagnostics() reads, for a component's parameter schema.
inline std::vector<composition::ParameterDoc> diagnostics_docs() {
  return {
      {"diagnostics_period", "number", "0", "[0, 3600)", "s",
       "period of the diagnostics output (0: no diagnostics)"},
      {"hardware_id", "string", "the component's name", "", "", "hardware_id of the diagnostics"}};
}

// Reads `diagnostics_period` and, when it is positive, publishes what `collect` returns on the
// component's `diagnostics` output at that period.
template <class Collect>
void report_diagnostics(composition::Context& context, Collect collect) {
  const composition::Parameters& p = context.parameters();
  const double period = p.get<double>("diagnostics_period", 0.0);
  p.check(period >= 0 && period < 3600, "diagnostics_period",
          "must be in [0, 3600) seconds (0: no diagnostics)");
  if (period <= 0) return;
  auto publisher = context.publisher<diagnostic_msgs::msg::DiagnosticArray>("diagnostics");
  const std::string hardware_id = p.get<std::string>("hardware_id", context.name());
  context.timer(composition::from_seconds(period),
                [&context, publisher, hardware_id, collect]() mutable {
                  publisher.publish(to_message(context.now(), collect(), hardware_id));
                });
}

}  // namespace engrais::components
