// CoLa B framing and LMDscandata parsing on arbitrary bytes. Besides not crashing, the parser must
// give the same frames whether a stream comes whole or in pieces, and never hold more than a
// TiM's largest frame plus the piece just fed.
#include <cstdlib>

#include "engrais/sick_tim/cola_b.hpp"
#include "split_points.hpp"

using namespace engrais::sick_tim;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto input = engrais::fuzz::split_input(data, size);

  const auto same = [](Bytes b) { return b; };
  FrameParser whole;
  const auto expected = engrais::fuzz::frames_of(whole, input.stream, {input.stream.size()}, same);
  FrameParser pieces;
  const auto got =
      engrais::fuzz::frames_of(pieces, input.stream, input.pieces, same, kMaxTimPayload + 9);
  if (got != expected) std::abort();

  for (const Bytes& payload : expected) {
    try {
      const ScanTelegram t = parse_scan(payload);
      const Scan s = to_scan(t);
      if (s.ranges.size() != t.find("DIST1")->data.size()) std::abort();
    } catch (const TelegramError&) {
    }
    (void)command_of(payload);
  }
  return 0;
}
