// engrais::Heartbeat: the "keep going" flag the motor bridges wait for. Publishes /safety/heartbeat
// every 20 ms with emergency = false, unless a teleop node latched an emergency: then every
// heartbeat carries emergency = true until the teleop reports the emergency released.
#include <cmath>

#include "engrais/components/conversions.hpp"
#include "engrais/components/parameter_schema.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/parameter_table.hpp"
#include "engrais/msgs/engrais_msgs.hpp"

namespace engrais::drivers {

using composition::Context;

namespace {

struct HeartbeatSettings {
  std::string sender;  // default: the component's name
  double period = 0.02;
};

const composition::ParameterTable<HeartbeatSettings>& table() {
  static const composition::ParameterTable<HeartbeatSettings> t = [] {
    using H = HeartbeatSettings;
    composition::ParameterTable<H> t;
    t.custom(
        "sender",
        [](const composition::Parameters& p, H& h) { h.sender = p.get<std::string>("sender", ""); },
        {"sender", "string", "", "", "", "the heartbeat's sender"},
        [](const H& h) {
          return h.sender.empty() ? "the component's name" : "'" + h.sender + "'";
        });
    // At most 0.25 s: the watchdogs stop the robot after 0.5 s of silence.
    t.seconds_number("period", &H::period, 0.25, "a heartbeat this often");
    return t;
  }();
  return t;
}

}  // namespace

class HeartbeatComponent final : public composition::Component {
 public:
  explicit HeartbeatComponent(Context& context) : context_(context) {
    const HeartbeatSettings settings = table().read(context.parameters());
    sender_ = settings.sender.empty() ? context.name() : settings.sender;
    period_ = settings.period;
    publisher_ = context.publisher<engrais_msgs::msg::Heartbeat>("heartbeat");
    context.subscribe<engrais_msgs::msg::TeleopCommand>(
        "teleop", [this](const std::shared_ptr<const engrais_msgs::msg::TeleopCommand>& m) {
          if (m->emergency() != emergency_) {
            emergency_ = m->emergency();
            if (emergency_) {
              context_.logger().warn() << "emergency latched by teleop";
            } else {
              context_.logger().info() << "emergency released by teleop";
            }
          }
        });
  }

  void start() override {
    timer_ = context_.timer(composition::from_seconds(period_), [this] { beat(); });
    beat();
  }
  void stop() override { context_.cancel_timer(timer_); }

 private:
  void beat() {
    engrais_msgs::msg::Heartbeat m;
    m.header(components::make_header(context_.now(), ""));
    m.emergency(emergency_);
    m.sender(sender_);
    m.sequence_number(sequence_++);
    publisher_.publish(std::move(m));
  }

  Context& context_;
  std::string sender_;
  double period_ = 0.02;
  composition::Publisher<engrais_msgs::msg::Heartbeat> publisher_;
  bool emergency_ = false;
  std::uint32_t sequence_ = 0;
  composition::TimerQueue::Id timer_{};
};

}  // namespace engrais::drivers

ENGRAIS_REGISTER_COMPONENT(engrais::drivers::HeartbeatComponent, "engrais::Heartbeat",
                           "publishes the safety heartbeat every 20 ms (sender, period); latches "
                           "a teleop emergency")
ENGRAIS_REGISTER_PARAMETER_TABLE("engrais::Heartbeat", engrais::drivers::table)
