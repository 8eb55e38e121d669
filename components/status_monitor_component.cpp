// engrais::StatusMonitor: the graph's health at a glance. Keeps the latest of every status that
// arrives on `diagnostics` (diagnostic_msgs/DiagnosticArray, from any host) and prints them as a
// table every `period` seconds; a status not renewed for `stale_after` seconds reads STALE.
// `engrais-host --status` adds one to a graph (on a host of its own for a split graph).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>

#include "engrais/components/diagnostics.hpp"
#include "engrais/components/parameter_schema.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/parameter_table.hpp"
#include "engrais/msgs/diagnostic_msgs.hpp"

namespace engrais::components {

namespace {

struct StatusMonitorSettings {
  double period = 1.0;
  double stale_after = 3.0;
  bool to_stdout = true;
};

const composition::ParameterTable<StatusMonitorSettings>& status_monitor_table() {
  static const composition::ParameterTable<StatusMonitorSettings> t = [] {
    using S = StatusMonitorSettings;
    using composition::Range;
    composition::ParameterTable<S> t;
    t.number("period", &S::period, Range::open(0, 3600), "s", "the table is printed this often");
    t.number("stale_after", &S::stale_after, Range::open(0, 3600), "s",
             "a status not renewed for this long reads STALE");
    t.choice<bool>("output", &S::to_stdout, {{"stdout", true}, {"log", false}},
                   "where the table goes: standard output, or the log (info)");
    return t;
  }();
  return t;
}

}  // namespace

class StatusMonitorComponent final : public composition::Component {
 public:
  explicit StatusMonitorComponent(composition::Context& context) : context_(context) {
    const StatusMonitorSettings settings = status_monitor_table().read(context.parameters());
    const double period = settings.period;
    stale_after_ = settings.stale_after;
    to_stdout_ = settings.to_stdout;
    context.subscribe<diagnostic_msgs::msg::DiagnosticArray>(
        "diagnostics",
        [this](const std::shared_ptr<const diagnostic_msgs::msg::DiagnosticArray>& m) {
          for (const auto& s : m->status()) latest_[s.name()] = {context_.now(), s};
        });
    context.timer(composition::from_seconds(period), [this] { print(); });
  }

  // The table as it would be printed now (tests read it).
  std::string table() const {
    std::ostringstream out;
    const composition::Time now = context_.now();
    std::size_t worst = 0, counts[4] = {0, 0, 0, 0};
    for (const auto& [name, entry] : latest_) {
      const double age = composition::to_seconds(now - entry.at);
      const std::uint8_t level = age > stale_after_
                                     ? diagnostic_level::STALE
                                     : std::min<std::uint8_t>(entry.status.level(), 3);
      ++counts[level];
      worst = std::max<std::size_t>(worst, level);
      char line[64];
      std::snprintf(line, sizeof line, "%-5s %5.1f s  ", level_name(level), age);
      out << line << name << ": " << entry.status.message() << " [" << entry.status.hardware_id()
          << "]\n";
    }
    std::ostringstream head;
    head << "graph health at t = " << composition::to_seconds(now) << " s: "
         << (latest_.empty() ? "no status yet" : level_name(static_cast<std::uint8_t>(worst)))
         << " (" << counts[0] << " ok, " << counts[1] << " warn, " << counts[2] << " error, "
         << counts[3] << " stale)\n";
    return head.str() + out.str();
  }

 private:
  struct Entry {
    composition::Time at{};
    diagnostic_msgs::msg::DiagnosticStatus status;
  };

  void print() {
    const std::string text = table();
    if (to_stdout_) {
      std::cout << text << std::flush;
    } else {
      context_.logger().info(text);
    }
  }

  composition::Context& context_;
  double stale_after_ = 3.0;
  bool to_stdout_ = true;
  std::map<std::string, Entry> latest_;
};

}  // namespace engrais::components

ENGRAIS_REGISTER_COMPONENT(engrais::components::StatusMonitorComponent, "engrais::StatusMonitor",
                           "diagnostics -> a table of the graph's health every period (period, "
                           "stale_after, output: stdout or log)")
ENGRAIS_REGISTER_PARAMETER_TABLE("engrais::StatusMonitor",
                                 engrais::components::status_monitor_table)
