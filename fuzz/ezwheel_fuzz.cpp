// The Ez-Wheel serial codec on arbitrary bytes. The frame parser must give the same frames whole or
// in pieces, and every frame that decodes as a request or a response must encode back to the
// same bytes (decoding loses nothing the wheel or the bridge acts on).
#include <cstdlib>

#include "engrais/ezwheel/protocol.hpp"
#include "split_points.hpp"

using namespace engrais::ezwheel;

namespace {

Bytes reencoded_response(const Response& r) {
  switch (r.kind) {
    case ResponseKind::kReadData:
      return make_read_response(r.session, r.data);
    case ResponseKind::kWriteAck:
      return make_write_ack(r.session);
    case ResponseKind::kError:
      return make_error_response(r.session);
  }
  std::abort();
}

Bytes reencoded_request(const Request& r) {
  const DataItem item{r.address, r.data_size};
  return r.type == kRequestWrite ? make_write_request(r.session, item, r.data)
                                 : make_read_request(r.session, item);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto input = engrais::fuzz::split_input(data, size);

  const auto bytes_of = [](Frame f) { return std::move(f.bytes); };
  FrameParser whole;
  const auto expected =
      engrais::fuzz::frames_of(whole, input.stream, {input.stream.size()}, bytes_of);
  FrameParser pieces;
  const auto got = engrais::fuzz::frames_of(pieces, input.stream, input.pieces, bytes_of);
  if (got != expected) std::abort();

  for (const Bytes& bytes : expected) {
    const Frame frame{bytes};
    if (const auto response = decode_response(frame)) {
      if (reencoded_response(*response) != bytes) std::abort();
      if (response->kind == ResponseKind::kReadData) {
        try {
          (void)decode_absolute_velocity_kmh(response->data);
        } catch (const std::invalid_argument&) {
        }
        try {
          (void)decode_battery_percent(response->data);
        } catch (const std::invalid_argument&) {
        }
        try {
          (void)decode_wheel_structure(response->data);
        } catch (const std::invalid_argument&) {
        }
      }
    }
    if (const auto request = decode_request(frame)) {
      if (reencoded_request(*request) != bytes) std::abort();
    }
  }
  return 0;
}
