// Checks that counted messages arrive complete and in order, then ends the run: the demo graph's
// sink, and the end-to-end check of the transport in the integration tests.
#include "engrais/components/parameter_schema.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/parameter_table.hpp"
#include "engrais/msgs/engrais_msgs.hpp"

namespace engrais::components {

using composition::Context;

namespace {

struct DemoCheckerSettings {
  std::uint64_t expected = 100;
  double timeout = 30.0;
  bool exit_when_done = true;
};

const composition::ParameterTable<DemoCheckerSettings>& checker_table() {
  static const composition::ParameterTable<DemoCheckerSettings> t = [] {
    using S = DemoCheckerSettings;
    composition::ParameterTable<S> t;
    t.integer<std::uint64_t>("expected", &S::expected, composition::Range::at_least(1), "messages",
                             "messages that must arrive, in order");
    t.seconds_number("timeout", &S::timeout, 1e9, "the check fails when they have not by then");
    t.flag("exit_when_done", &S::exit_when_done,
           "end the run with the check's result (0 or 1) once it is known");
    return t;
  }();
  return t;
}

}  // namespace

class DemoChecker final : public composition::Component {
 public:
  explicit DemoChecker(Context& context)
      : DemoChecker(context, checker_table().read(context.parameters())) {}

 private:
  DemoChecker(Context& context, const DemoCheckerSettings& settings)
      : context_(context),
        expected_(settings.expected),
        timeout_(settings.timeout),
        exit_when_done_(settings.exit_when_done) {
    context.subscribe<engrais_msgs::msg::Count>(
        "count",
        [this](const std::shared_ptr<const engrais_msgs::msg::Count>& m) { on_count(*m); });
    context.timer(composition::from_seconds(timeout_), [this] { on_timeout(); });
  }

  void on_count(const engrais_msgs::msg::Count& message) {
    if (finished_) return;
    if (message.value() != received_ + 1) {
      context_.logger().error() << "FAIL: expected message " << received_ + 1 << ", got "
                                << message.value();
      finish(1);
      return;
    }
    ++received_;
    if (received_ == expected_) {
      context_.logger().info() << "OK: received " << received_ << " of " << expected_
                               << " messages in order";
      finish(0);
    }
  }

  void on_timeout() {
    if (finished_) return;
    context_.logger().error() << "FAIL: timeout after " << timeout_ << " s with " << received_
                              << " of " << expected_ << " messages";
    finish(1);
  }

  void finish(int code) {
    finished_ = true;
    if (exit_when_done_) context_.shutdown(code);
  }

  Context& context_;
  std::uint64_t expected_;
  double timeout_;
  bool exit_when_done_;
  std::uint64_t received_ = 0;
  bool finished_ = false;
};

}  // namespace engrais::components

ENGRAIS_REGISTER_COMPONENT(engrais::components::DemoChecker, "engrais::DemoChecker",
                           "demo: checks counted messages arrive complete and in order, then exits")
ENGRAIS_REGISTER_PARAMETER_TABLE("engrais::DemoChecker", engrais::components::checker_table)
