// What both teleop components publish: the set point, the drive mode and (optionally) their own
// heartbeat carrying a latched emergency.
#pragma once

#include <string>

#include "engrais/components/conversions.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/teleop/teleop_mapper.hpp"

namespace engrais::drivers {

namespace drive_mode = engrais_msgs::msg::DriveMode_Constants;
// DriveMode.mode carries a teleop::Mode as its value.
static_assert(drive_mode::MANUAL == static_cast<std::uint8_t>(teleop::Mode::kManual) &&
              drive_mode::AUTOMATIC == static_cast<std::uint8_t>(teleop::Mode::kAutomatic));

class TeleopOutputs {
 public:
  explicit TeleopOutputs(composition::Context& context) : context_(context) {
    const auto& p = context.parameters();
    sender_ = p.get<std::string>("sender", context.name());
    heartbeat_enabled_ = p.get<bool>("heartbeat", true);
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

inline teleop::Mode read_mode(const composition::Parameters& p, const char* key) {
  const auto m = p.get<std::string>(key, "manual");
  if (m == "manual") return teleop::Mode::kManual;
  if (m == "automatic") return teleop::Mode::kAutomatic;
  p.fail(key, "must be 'manual' or 'automatic', got '" + m + "'");
}

}  // namespace engrais::drivers
