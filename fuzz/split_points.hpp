// Cuts a fuzzer input into a stream and the sizes of the pieces to feed it in, so that the same
// input always gives the same chunking and the fuzzer can explore chunkings too.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

namespace engrais::fuzz {

struct SplitInput {
  std::span<const std::uint8_t> stream;
  std::vector<std::size_t> pieces;  // sizes, summing to stream.size()
};

// The first byte seeds the piece sizes (1..64 bytes); the rest is the stream.
inline SplitInput split_input(const std::uint8_t* data, std::size_t size) {
  SplitInput in;
  if (size == 0) return in;
  std::uint32_t state = data[0] * 2654435761u + 1;
  in.stream = std::span(data + 1, size - 1);
  for (std::size_t left = in.stream.size(); left > 0;) {
    state = state * 1103515245u + 12345u;
    const std::size_t piece = std::min<std::size_t>(left, 1 + (state >> 16) % 64);
    in.pieces.push_back(piece);
    left -= piece;
  }
  return in;
}

// Feeds `stream` to `parser` in pieces of the given sizes and returns every frame, as the bytes
// `take` makes of what next() returns. Aborts when the parser holds more than `max_held` bytes
// beyond the piece just fed.
template <class Parser, class Take>
std::vector<std::vector<std::uint8_t>> frames_of(Parser& parser,
                                                 std::span<const std::uint8_t> stream,
                                                 const std::vector<std::size_t>& pieces, Take take,
                                                 std::size_t max_held = SIZE_MAX) {
  std::vector<std::vector<std::uint8_t>> frames;
  std::size_t at = 0;
  for (std::size_t n : pieces) {
    parser.feed(stream.subspan(at, n));
    at += n;
    while (auto f = parser.next()) frames.push_back(take(std::move(*f)));
    if (max_held != SIZE_MAX && parser.buffered() > max_held + n) std::abort();
  }
  return frames;
}

}  // namespace engrais::fuzz
