// Publishes `count` counted messages, one every `period` seconds: the demo graph's source.
#include "engrais/components/parameter_schema.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/parameter_table.hpp"
#include "engrais/msgs/engrais_msgs.hpp"

namespace engrais::components {

using composition::Context;

namespace {

struct DemoCounterSettings {
  std::uint64_t count = 100;
  double period = 0.01;
};

const composition::ParameterTable<DemoCounterSettings>& counter_table() {
  static const composition::ParameterTable<DemoCounterSettings> t = [] {
    using S = DemoCounterSettings;
    composition::ParameterTable<S> t;
    t.integer<std::uint64_t>("count", &S::count, composition::Range::any(), "messages",
                             "messages to publish, numbered from 1");
    t.seconds_number("period", &S::period, 1e9, "one message this often");
    return t;
  }();
  return t;
}

}  // namespace

class DemoCounter final : public composition::Component {
 public:
  explicit DemoCounter(Context& context)
      : DemoCounter(context, counter_table().read(context.parameters())) {}

 private:
  DemoCounter(Context& context, const DemoCounterSettings& settings)
      : context_(context),
        count_(settings.count),
        period_(settings.period),
        publisher_(context.publisher<engrais_msgs::msg::Count>("count")) {
    timer_ = context.timer(composition::from_seconds(period_), [this] { tick(); });
  }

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
ENGRAIS_REGISTER_PARAMETER_TABLE("engrais::DemoCounter", engrais::components::counter_table)
