// What both teleop components publish: the set point, the drive mode and (optionally) their own
// heartbeat carrying a latched emergency.
#pragma once

#include <string>

#include "engrais/components/conversions.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/parameter_table.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/teleop/teleop_mapper.hpp"

namespace engrais::drivers {

namespace drive_mode = engrais_msgs::msg::DriveMode_Constants;
// DriveMode.mode carries a teleop::Mode as its value.
static_assert(drive_mode::MANUAL == static_cast<std::uint8_t>(teleop::Mode::kManual) &&
              drive_mode::AUTOMATIC == static_cast<std::uint8_t>(teleop::Mode::kAutomatic));

struct TeleopOutputSettings {
  // Not an aggregate: GCC 12 at -O3 warns, wrongly, that the sender of a Ps4TeleopSettings{}
  // may be used uninitialised.
  TeleopOutputSettings() = default;
  std::string sender;  // empty: the component's name
  bool heartbeat = true;
};

// The keys of both teleop components' outputs, included in their tables.
inline composition::ParameterTable<TeleopOutputSettings> teleop_outputs_table() {
  using S = TeleopOutputSettings;
  composition::ParameterTable<S> t;
  t.text("sender", &S::sender, "the sender of its heartbeat (none: the component's name)");
  t.flag("heartbeat", &S::heartbeat,
         "publish its own heartbeat (carrying a latched emergency) on the heartbeat port");
  return t;
}

// The mode a teleop node or the mixer starts in, as a table entry.
template <class S>
void add_initial_mode(composition::ParameterTable<S>& t, teleop::Mode S::*member) {
  t.template choice<teleop::Mode>(
      "initial_mode", member,
      {{"manual", teleop::Mode::kManual}, {"automatic", teleop::Mode::kAutomatic}},
      "the mode before the first change");
}

class TeleopOutputs {
 public:
  TeleopOutputs(composition::Context& context, const TeleopOutputSettings& settings)
      : context_(context) {
    sender_ = settings.sender.empty() ? context.name() : settings.sender;
    heartbeat_enabled_ = settings.heartbeat;
    command_ = context.publisher<engrais_msgs::msg::TeleopCommand>("command");
    mode_ = context.publisher<engrais_msgs::msg::DriveMode>("mode");
    if (heartbeat_enabled_)
      heartbeat_ = context.publisher<engrais_msgs::msg::Heartbeat>("heartbeat");
  }

  void publish(const teleop::TeleopState& s, bool mode_changed) {
    const auto now = context_.now();
    engrais_msgs::msg::TeleopCommand c;
    c.header(components::make_header(now, "base_link"));
    c.linear(s.linear);
    c.angular(s.angular);
    c.deadman(s.deadman);
    c.emergency(s.emergency);
    command_.publish(std::move(c));
    // The mode goes out on every change and once a second, for late joiners.
    if (mode_changed || !last_mode_ || now - *last_mode_ >= std::chrono::seconds(1)) {
      engrais_msgs::msg::DriveMode m;
      m.header(components::make_header(now, ""));
      m.mode(static_cast<std::uint8_t>(s.mode));
      mode_.publish(std::move(m));
      last_mode_ = now;
      if (mode_changed) {
        context_.logger().info() << "mode: "
                                 << (s.mode == teleop::Mode::kManual ? "manual" : "automatic");
      }
    }
    if (s.emergency != emergency_) {
      if (s.emergency) {
        context_.logger().warn() << "EMERGENCY latched";
      } else {
        context_.logger().info() << "emergency released";
      }
      emergency_ = s.emergency;
    }
  }

  void beat() {
    if (!heartbeat_enabled_) return;
    engrais_msgs::msg::Heartbeat h;
    h.header(components::make_header(context_.now(), ""));
    h.emergency(emergency_);
    h.sender(sender_);
    h.sequence_number(sequence_++);
    heartbeat_.publish(std::move(h));
  }

 private:
  composition::Context& context_;
  std::string sender_;
  bool heartbeat_enabled_ = true;
  composition::Publisher<engrais_msgs::msg::TeleopCommand> command_;
  composition::Publisher<engrais_msgs::msg::DriveMode> mode_;
  composition::Publisher<engrais_msgs::msg::Heartbeat> heartbeat_;
  std::optional<composition::Time> last_mode_;
  bool emergency_ = false;
  std::uint32_t sequence_ = 0;
};

}  // namespace engrais::drivers
