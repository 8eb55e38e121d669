#include "engrais/ezwheel/wheel_link.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace engrais::ezwheel {

namespace {
constexpr double kKmhPerMps = 3.6;
}

void WheelLinkConfig::validate() const {
  const auto positive = [](Duration d, const char* name) {
    if (d <= Duration{0}) throw std::invalid_argument(std::string(name) + " must be positive");
  };
  if (!(max_speed > 0.0) || max_speed * kKmhPerMps > 102.3) {
    throw std::invalid_argument("max_speed must be in (0, 28.4] m/s (10-bit 0.1 km/h field)");
  }
  positive(send_period, "send_period");
  positive(poll_period, "poll_period");
  positive(response_timeout, "response_timeout");
  positive(heartbeat_timeout, "heartbeat_timeout");
  positive(command_timeout, "command_timeout");
  if (send_period > std::chrono::milliseconds(100)) {
    throw std::invalid_argument(
        "send_period must be at most 0.1 s: the wheel stops without a "
        "command for 100 ms");
  }
  if (response_timeout >= send_period) {
    throw std::invalid_argument("response_timeout must be shorter than send_period");
  }
  if (lost_after < 1) throw std::invalid_argument("lost_after must be at least 1");
}

WheelLink::WheelLink(ByteChannel& channel, WheelLinkConfig config)
    : channel_(&channel),
      config_(config),
      heartbeat_(config.heartbeat_timeout),
      command_(config.command_timeout),
      send_schedule_(config.send_period),
      poll_schedule_(config.poll_period) {
  config_.validate();
}

void WheelLink::on_command(Time now, double speed_mps) {
  command_.set(now, std::isfinite(speed_mps) ? speed_mps : 0.0);
}

void WheelLink::on_heartbeat(Time now, const std::string& sender, bool emergency) {
  heartbeat_.on_heartbeat(now, sender, emergency);
}

std::string WheelLink::stop_reason(Time now) const {
  if (auto why = heartbeat_.reason(now); !why.empty()) return why;
  if (!command_.ever_set()) return "no wheel command received yet";
  if (!command_.fresh(now)) return "wheel command older than the command timeout";
  return {};
}

std::string WheelLink::stop_cause(Time now) const {
  if (auto why = heartbeat_.cause(now); !why.empty()) return why;
  return stop_reason(now);  // the command's reasons carry no figures
}

double WheelLink::target(Time now) const {
  if (!stop_reason(now).empty()) return 0.0;
  return std::clamp(command_.value(now), -config_.max_speed, config_.max_speed);
}

void WheelLink::update(Time now) {
  receive(now);
  if (pending_ && now - pending_->sent > config_.response_timeout) {
    ++stats_.timeouts;
    fail("no answer to session " + to_hex(std::span(&pending_->session, 1)));
    pending_.reset();
  }
  // Keyed on the cause, not the reason: the reason's silence length changes at every update.
  if (auto cause = stop_cause(now); cause != last_stop_cause_) {
    const std::string why = stop_reason(now);
    events_.push_back(why.empty() ? "wheel released: commands are forwarded"
                                  : "wheel stopped: " + why);
    last_stop_cause_ = cause;
  }
  if (send_schedule_.due(now)) {
    if (pending_) {  // the velocity write has priority over a slow answer
      ++stats_.timeouts;
      fail("answer overtaken by the next velocity write");
      pending_.reset();
    }
    send(now, Kind::kVelocity);
  } else if (!pending_ && !reads_.empty() &&
             send_schedule_.remaining(now) >= config_.send_period / 4) {
    // A read started just before a velocity write would only be overtaken by it.
    const Kind kind = reads_.front();
    reads_.pop_front();
    send(now, kind);
  }
  if (poll_schedule_.due(now) && !round_active_) {
    reads_ = {Kind::kReadStructure, Kind::kReadVelocity, Kind::kReadBattery};
    round_active_ = true;
    round_ = {};
    round_direction_.reset();
    round_speed_kmh_.reset();
  }
  finish_round_if_done(now);
}

void WheelLink::send(Time now, Kind kind) {
  const std::uint8_t s = session_.current();
  Bytes frame;
  switch (kind) {
    case Kind::kVelocity:
      frame = make_velocity_request(s, target(now) * kKmhPerMps, config_.forward_is_clockwise);
      ++stats_.velocity_writes;
      break;
    case Kind::kReadVelocity:
      frame = make_read_request(s, kAbsoluteVelocity);
      break;
    case Kind::kReadBattery:
      frame = make_read_request(s, kBatteryLevel);
      break;
    case Kind::kReadStructure:
      frame = make_read_request(s, kWheelStructure);
      break;
  }
  if (kind != Kind::kVelocity) ++stats_.reads;
  channel_->write(frame);
  pending_ = Pending{kind, s, now};
}

void WheelLink::receive(Time now) {
  std::array<std::uint8_t, 256> buf;
  for (;;) {
    const std::size_t n = channel_->read_available(buf);
    if (n == 0) break;
    parser_.feed(std::span(buf.data(), n));
  }
  while (auto frame = parser_.next()) {
    std::string why;
    const auto response = decode_response(*frame, &why);
    if (!response) {
      ++stats_.bad_bytes;
      events_.push_back("ignored frame: " + why);
      continue;
    }
    if (!pending_ || response->session != pending_->session) {
      ++stats_.wrong_session;
      events_.push_back("ignored response with session " +
                        to_hex(std::span(&response->session, 1)) +
                        (pending_ ? ", waiting for " + to_hex(std::span(&pending_->session, 1))
                                  : std::string(", nothing pending")));
      continue;
    }
    complete(now, *response);
  }
  for (const auto& e : parser_.take_errors()) {
    stats_.bad_bytes += e.skipped;
    if (stats_.bad_bytes == e.skipped) events_.push_back("serial framing: " + e.what);
  }
}

void WheelLink::complete(Time now, const Response& r) {
  const Pending p = *pending_;
  pending_.reset();
  session_.advance();  // the wheel answered this session, whatever the answer
  ++stats_.answered;
  if (r.kind == ResponseKind::kError) {
    ++stats_.error_responses;
    fail("wheel answered with an error frame");
    return;
  }
  const bool want_data = p.kind != Kind::kVelocity;
  if (want_data != (r.kind == ResponseKind::kReadData)) {
    fail("response type does not match the request");
    return;
  }
  try {
    switch (p.kind) {
      case Kind::kVelocity:
        break;
      case Kind::kReadVelocity:
        round_speed_kmh_ = decode_absolute_velocity_kmh(r.data);
        break;
      case Kind::kReadBattery:
        round_.battery_percent = decode_battery_percent(r.data);
        break;
      case Kind::kReadStructure: {
        round_.structure = decode_wheel_structure(r.data);
        round_direction_ = round_.structure->direction;
        break;
      }
    }
  } catch (const std::invalid_argument& e) {
    fail(e.what());
    return;
  }
  if (lost_) events_.push_back("wheel answering again");
  lost_ = false;
  consecutive_failures_ = 0;
  (void)now;
}

void WheelLink::fail(const std::string& why) {
  ++consecutive_failures_;
  if (consecutive_failures_ == 1 && !lost_) events_.push_back("wheel exchange failed: " + why);
  if (consecutive_failures_ >= config_.lost_after && !lost_) {
    lost_ = true;
    events_.push_back("wheel not answering: " + std::to_string(consecutive_failures_) +
                      " failed exchanges in a row (last: " + why + ")");
  }
}

void WheelLink::finish_round_if_done(Time now) {
  if (!round_active_ || !reads_.empty()) return;
  if (pending_ && pending_->kind != Kind::kVelocity) return;
  round_active_ = false;
  if (!round_speed_kmh_ && round_.battery_percent < 0 && !round_.structure) return;
  round_.stamp = now;
  if (round_speed_kmh_) {
    // The absolute velocity has no sign; the structure's direction bits give it (NaN: unknown).
    if (!round_direction_) {
      round_.speed = std::nan("");
    } else {
      const Rotation dir = *round_direction_;
      const double forward = (dir == Rotation::kClockwise) == config_.forward_is_clockwise ? 1 : -1;
      round_.speed = dir == Rotation::kNone ? 0.0 : forward * *round_speed_kmh_ / kKmhPerMps;
    }
  }
  reading_ = round_;
}

}  // namespace engrais::ezwheel
