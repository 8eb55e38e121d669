// engrais::SickTim: a SICK TiM lidar over TCP in CoLa B. start() connects and subscribes to scan
// events; a short timer then reads the socket without blocking, reassembles frames and publishes
// each LMDscandata telegram as a LaserScan, stamped from the scanner's clock; a scan that arrived
// more than a scan period late is dropped. Corrupt frames are logged and skipped. A scanner that is
// not there at start (a board boots before its sensors) or that drops later is retried without
// blocking, first after reconnect_period, then twice as long each time up to reconnect_max_period;
// the component never fails on it, and logs each change of the link's state.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "engrais/components/conversions.hpp"
#include "engrais/components/parameter_schema.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/parameter_table.hpp"
#include "engrais/composition/repeat_limited_log.hpp"
#include "engrais/msgs/sensor_msgs.hpp"
#include "engrais/sick_tim/cola_b.hpp"
#include "engrais/sick_tim/scan_clock.hpp"
#include "engrais/sick_tim/tcp_client.hpp"

namespace engrais::drivers {

using composition::Context;
using composition::Parameters;

namespace {

using composition::ParameterTable;
using composition::Range;

struct SickTimSettings {
  std::string host;
  int port = 2112;
  std::string frame_id = "laser";
  double poll_period = 0.005;
  double connect_timeout = 3.0;
  double reconnect_period = 1.0;
  double reconnect_max_period = 8.0;
  sick_tim::ScanConversion conversion;
  bool send_start_commands = true;
};

const ParameterTable<SickTimSettings>& table() {
  static const ParameterTable<SickTimSettings> t = [] {
    using S = SickTimSettings;
    ParameterTable<S> t;
    t.text("host", &S::host, "the scanner's address");
    t.required();
    t.integer<int>("port", &S::port, Range::closed(1, 65535), "", "the scanner's TCP port");
    t.text("frame_id", &S::frame_id, "frame of the published scans");
    t.seconds_number("poll_period", &S::poll_period, 0.05, "the socket is read this often");
    t.seconds_number("connect_timeout", &S::connect_timeout, 60.0, "one connection attempt");
    t.seconds_number("reconnect_period", &S::reconnect_period, 3600.0,
                     "a missing scanner is retried first after this, then twice as long each "
                     "time");
    t.seconds_number("reconnect_max_period", &S::reconnect_max_period, 3600.0,
                     "up to this period (at least reconnect_period)");
    t.rule(
        "reconnect_max_period",
        [](const S& s) { return s.reconnect_max_period >= s.reconnect_period; },
        "must be at least reconnect_period");
    t.number(
        "range_min", [](S& s) -> double& { return s.conversion.range_min; }, Range::at_least(0),
        "m", "shorter ranges are the scanner's error codes");
    t.number(
        "range_max", [](S& s) -> double& { return s.conversion.range_max; }, Range::above(0), "m",
        "longer ranges are dropped (more than range_min)");
    t.rule(
        "range_max", [](const S& s) { return s.conversion.range_max > s.conversion.range_min; },
        "must exceed range_min >= 0");
    t.number(
        "angle_offset_deg", [](S& s) -> double& { return s.conversion.angle_offset_deg; },
        Range::any(), "deg",
        "added to the device's angles (its 0 degrees points along its right side)");
    t.flag("send_start_commands", &S::send_start_commands,
           "send the commands that start the scan events at connection");
    return t;
  }();
  return t;
}

}  // namespace

class SickTimComponent final : public composition::Component {
 public:
  explicit SickTimComponent(Context& context) : context_(context) {
    const SickTimSettings settings = table().read(context.parameters());
    host_ = settings.host;
    port_ = static_cast<std::uint16_t>(settings.port);
    frame_id_ = settings.frame_id;
    poll_period_ = settings.poll_period;
    connect_timeout_ = settings.connect_timeout;
    reconnect_period_ = settings.reconnect_period;
    reconnect_max_period_ = settings.reconnect_max_period;
    conversion_ = settings.conversion;
    send_start_ = settings.send_start_commands;
    publisher_ = context.publisher<sensor_msgs::msg::LaserScan>("scan");
  }

  void start() override {
    client_ = std::make_unique<sick_tim::TcpClient>(host_, port_);
    retry_delay_ = reconnect_period_;
    next_reconnect_ = context_.now();  // the first attempt at the first poll
    context_.logger().info() << "connecting to the SICK TiM at " << client_->endpoint();
    timer_ = context_.timer(composition::from_seconds(poll_period_), [this] { poll(); });
  }

  void stop() override {
    if (!client_) return;
    context_.cancel_timer(timer_);
    if (client_->state() == sick_tim::TcpClient::State::kConnected) {
      try {
        const std::uint8_t off[] = {0x00};
        client_->send(sick_tim::encode_command("sEN LMDscandata", off));
      } catch (const std::runtime_error&) {
      }
    }
    client_.reset();
    stale_log_.flush();
    context_.logger().info() << "published " << published_ << " scans, dropped " << dropped_
                             << " frames and " << stale_ << " late scans";
  }

 private:
  void on_connected() {
    parser_ = sick_tim::FrameParser();
    scan_clock_.reset();
    if (send_start_) {
      for (const auto& c : sick_tim::start_commands()) client_->send(c);
    }
    context_.logger().info() << "connected to " << client_->endpoint()
                             << (failures_ > 0
                                     ? " after " + std::to_string(failures_) + " failed attempts"
                                     : std::string());
    failures_ = 0;
    retry_delay_ = reconnect_period_;
  }

  // Closes the link and schedules the next attempt: the first failure of a run of them is a
  // warning, the others are counted (a reminder every tenth) so that an absent scanner does not
  // flood the log.
  void on_failure(const std::string& why, composition::Time now) {
    const bool was_connected = client_->state() == sick_tim::TcpClient::State::kConnected;
    client_->close();
    ++failures_;
    if (was_connected || failures_ == 1) {
      context_.logger().warn() << "SICK TiM " << (was_connected ? "lost" : "unreachable") << ": "
                               << why << "; retrying in " << retry_delay_
                               << " s, then backing off to every " << reconnect_max_period_
                               << " s (no scans meanwhile)";
    } else if (failures_ % 10 == 0) {
      context_.logger().warn() << "SICK TiM still unreachable after " << failures_
                               << " attempts: " << why;
    }
    next_reconnect_ = now + composition::from_seconds(retry_delay_);
    retry_delay_ = std::min(2 * retry_delay_, reconnect_max_period_);
  }

  void poll() {
    const auto now = context_.now();
    try {
      using State = sick_tim::TcpClient::State;
      if (client_->state() == State::kClosed) {
        if (now < next_reconnect_) return;
        connect_started_ = now;
        client_->begin_connect();
      }
      if (client_->state() == State::kConnecting) {
        if (!client_->finish_connect(std::chrono::milliseconds(0))) {
          // An absent host answers nothing at all: give up this attempt after connect_timeout.
          if (now - connect_started_ > composition::from_seconds(connect_timeout_))
            throw std::runtime_error(client_->endpoint() + ": no answer within " +
                                     std::to_string(connect_timeout_) + " s");
          return;
        }
        on_connected();
      }
      // Bounded per tick so a flood cannot starve the executor's other callbacks.
      for (int i = 0; i < 64; ++i) {
        const std::size_t n = client_->receive(buffer_);
        if (n == 0) break;
        parser_.feed(std::span(buffer_.data(), n));
      }
    } catch (const std::runtime_error& e) {
      on_failure(e.what(), now);
    }
    while (auto payload = parser_.next()) handle(*payload, now);
    for (const auto& e : parser_.take_errors()) drop(e);
    stale_log_.flush();
  }

  void handle(const sick_tim::Bytes& payload, composition::Time now) {
    const auto cmd = sick_tim::command_of(payload);
    if (cmd.name != "LMDscandata" || (cmd.type != "sSN" && cmd.type != "sRA")) {
      context_.logger().debug() << "scanner replied " << cmd.type << " " << cmd.name;
      return;
    }
    sick_tim::Scan scan;
    sick_tim::ScanClock::Verdict when{};
    try {
      const sick_tim::ScanTelegram telegram = sick_tim::parse_scan(payload);
      scan = sick_tim::to_scan(telegram, conversion_);
      // A TiM that does not state its frequency runs at 15 Hz.
      const double period =
          telegram.scan_frequency > 0 ? 100.0 / telegram.scan_frequency : 1 / 15.0;
      when = scan_clock_.on_scan(now, telegram.time_since_startup_us,
                                 composition::from_seconds(period));
    } catch (const sick_tim::TelegramError& e) {
      drop(e.what());
      return;
    }
    if (when.stale) {
      ++stale_;
      stale_log_.warn("dropped scans that arrived more than one scan period late");
      return;
    }
    auto m = std::make_shared<sensor_msgs::msg::LaserScan>();
    m->header(components::make_header(when.stamp, frame_id_));
    m->angle_min(scan.angle_min);
    m->angle_max(scan.angle_max);
    m->angle_increment(scan.angle_increment);
    m->time_increment(scan.time_increment);
    m->scan_time(scan.scan_time);
    m->range_min(static_cast<float>(conversion_.range_min));
    m->range_max(static_cast<float>(conversion_.range_max));
    m->ranges(std::move(scan.ranges));
    m->intensities(std::move(scan.intensities));
    publisher_.publish(std::shared_ptr<const sensor_msgs::msg::LaserScan>(std::move(m)));
    ++published_;
  }

  void drop(const std::string& why) {
    ++dropped_;
    // The first few in full, then a reminder now and then: a bad cable must not flood the log.
    if (dropped_ <= 5 || dropped_ % 100 == 0) {
      context_.logger().warn() << "dropped frame #" << dropped_ << ": " << why;
    }
  }

  Context& context_;
  std::string host_;
  std::uint16_t port_ = 2112;
  std::string frame_id_;
  double poll_period_ = 0.005;
  double connect_timeout_ = 3.0;
  double reconnect_period_ = 1.0;
  double reconnect_max_period_ = 8.0;
  double retry_delay_ = 1.0;
  std::uint64_t failures_ = 0;  // since the last connection
  composition::Time connect_started_{};
  bool send_start_ = true;
  sick_tim::ScanConversion conversion_;
  composition::Publisher<sensor_msgs::msg::LaserScan> publisher_;
  std::unique_ptr<sick_tim::TcpClient> client_;
  sick_tim::FrameParser parser_;
  std::array<std::uint8_t, 16384> buffer_{};
  composition::Time next_reconnect_{};
  composition::TimerQueue::Id timer_{};
  std::uint64_t published_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint64_t stale_ = 0;
  sick_tim::ScanClock scan_clock_;
  composition::RepeatLimitedLog stale_log_{context_.logger(), context_.clock()};
};

}  // namespace engrais::drivers

ENGRAIS_REGISTER_COMPONENT(engrais::drivers::SickTimComponent, "engrais::SickTim",
                           "SICK TiM lidar over TCP, CoLa B (host, port 2112, frame_id) -> "
                           "LaserScan")
ENGRAIS_REGISTER_PARAMETER_TABLE("engrais::SickTim", engrais::drivers::table)
