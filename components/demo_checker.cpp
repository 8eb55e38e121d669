// Checks that counted messages arrive complete and in order, then ends the run: the demo graph's
// sink, and the end-to-end check of the transport in the integration tests.
#include "engrais/composition/component.hpp"
#include "engrais/msgs/engrais_msgs.hpp"

namespace engrais::components {

using composition::Context;

class DemoChecker final : public composition::Component {
 public:
  explicit DemoChecker(Context& context)
      : context_(context),
        expected_(context.parameters().get<std::uint64_t>("expected", 100)),
        timeout_(context.parameters().get_seconds("timeout", 30.0)),
        exit_when_done_(context.parameters().get<bool>("exit_when_done", true)) {
    context.parameters().check(expected_ > 0, "expected", "must be at least 1");
    context.subscribe<engrais_msgs::msg::Count>(
        "count",
        [this](const std::shared_ptr<const engrais_msgs::msg::Count>& m) { on_count(*m); });
    context.timer(composition::from_seconds(timeout_), [this] { on_timeout(); });
  }

 private:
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
