// Publishes `count` counted messages, one every `period` seconds: the demo graph's source.
#include "engrais/composition/component.hpp"
#include "engrais/msgs/engrais_msgs.hpp"

namespace engrais::components {

using composition::Context;

class DemoCounter final : public composition::Component {
 public:
  explicit DemoCounter(Context& context)
      : context_(context),
        count_(context.parameters().get<std::uint64_t>("count", 100)),
        period_(context.parameters().get_seconds("period", 0.01)),
        publisher_(context.publisher<engrais_msgs::msg::Count>("count")) {
    timer_ = context.timer(composition::from_seconds(period_), [this] { tick(); });
  }

 private:
  void tick() {
    if (sent_ >= count_) {
      context_.cancel_timer(timer_);
      context_.logger().info() << "sent " << sent_ << " messages";
      return;
    }
    engrais_msgs::msg::Count message;
    message.header().stamp(composition::to_stamp(context_.now()));
    message.header().frame_id(context_.name());
    message.value(++sent_);
    publisher_.publish(std::move(message));
  }

  Context& context_;
  std::uint64_t count_;
  double period_;
  composition::Publisher<engrais_msgs::msg::Count> publisher_;
  composition::TimerQueue::Id timer_ = 0;
  std::uint64_t sent_ = 0;
};

}  // namespace engrais::components

ENGRAIS_REGISTER_COMPONENT(engrais::components::DemoCounter, "engrais::DemoCounter",
                           "demo: publishes counted messages (count, period)")
