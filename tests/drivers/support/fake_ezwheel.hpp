// A simulated Ez-Wheel for tests: parses the requests it is sent and answers as the protocol's
// tables (engrais/ezwheel/protocol.hpp) describe, echoing the session ID. Faults can be injected
// per answer.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "engrais/ezwheel/protocol.hpp"

namespace engrais::testing {

class FakeEzWheel {
 public:
  enum class Fault { kNone, kSilent, kError, kBadCrc, kWrongSession, kGarbageFirst };

  // Bytes from the host in, bytes to the host out.
  std::vector<std::uint8_t> handle(std::span<const std::uint8_t> bytes) {
    parser_.feed(bytes);
    std::vector<std::uint8_t> out;
    while (auto frame = parser_.next()) {
      auto request = ezwheel::decode_request(*frame);
      if (!request) continue;
      requests.push_back(*request);
      const Fault fault = faults.empty() ? Fault::kNone : faults.front();
      if (!faults.empty()) faults.pop_front();
      if (fault == Fault::kSilent) continue;
      std::uint8_t session = request->session;
      if (fault == Fault::kWrongSession) session = session == 0x1F ? 0x10 : session + 1;
      ezwheel::Bytes reply;
      if (fault == Fault::kError) {
        reply = ezwheel::make_error_response(session);
      } else if (request->type == ezwheel::kRequestWrite) {
        if (request->address == ezwheel::kSetVelocity.address && request->data.size() == 4) {
          velocity_data = request->data;
        }
        reply = ezwheel::make_write_ack(session);
      } else {
        reply = ezwheel::make_read_response(session, read_data(request->address));
      }
      if (fault == Fault::kBadCrc) reply.back() ^= 0x5A;
      if (fault == Fault::kGarbageFirst) out.insert(out.end(), {0x00, 0xAA, 0x42, 0x13});
      out.insert(out.end(), reply.begin(), reply.end());
    }
    return out;
  }

  // Last velocity command as (signed units of 0.1 km/h, clockwise positive).
  std::optional<int> last_velocity() const {
    if (velocity_data.size() != 4) return std::nullopt;
    const int units = velocity_data[2] | (velocity_data[3] << 8);
    return velocity_data[0] == 0x16 ? -units : units;
  }

  std::vector<std::uint8_t> read_data(const std::array<std::uint8_t, 4>& address) const {
    if (address == ezwheel::kAbsoluteVelocity.address) return {0x42, 0x01};  // seed: 32.2 km/h
    if (address == ezwheel::kBatteryLevel.address) return {battery};
    if (address == ezwheel::kWheelStructure.address) return structure;
    return {};
  }

  std::vector<ezwheel::Request> requests;
  std::deque<Fault> faults;
  std::vector<std::uint8_t> velocity_data;
  std::uint8_t battery = 0x42;                                  // seed: 66 %
  std::vector<std::uint8_t> structure{0xC5, 0x08, 0x0A, 0x84};  // the protocol's worked example

 private:
  ezwheel::FrameParser parser_;
};

}  // namespace engrais::testing
