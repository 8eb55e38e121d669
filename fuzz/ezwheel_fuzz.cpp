// The Ez-Wheel serial codec on arbitrary bytes. The frame parser must give the same frames whole or
// in pieces, and whatever a frame decodes to (request or response) must encode to a frame that
// decodes to the same again. The decoder ignores the bytes the bridge does not act on (frame ids,
// the length of an acknowledgement), so encoding does not give back the very same bytes.
#include <cstdlib>
#include <stdexcept>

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
      const auto again = decode_response(Frame{reencoded_response(*response)});
      if (!again || again->kind != response->kind || again->session != response->session ||
          again->data != response->data)
        std::abort();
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
      const auto again = decode_request(Frame{reencoded_request(*request)});
      if (!again || again->session != request->session || again->type != request->type ||
          again->address != request->address || again->data_size != request->data_size ||
          again->data != request->data)
        std::abort();
    }
  }
  return 0;
}
