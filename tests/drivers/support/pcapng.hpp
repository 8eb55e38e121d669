// A tiny pcapng reader for the SICK captures: the TCP payload of every captured Ethernet/IPv4
// packet, reassembled in sequence-number order per direction. Enough for test vectors, no more.
#pragma once

#include <cstdint>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace engrais::testing {

inline std::vector<std::uint8_t> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Payload bytes of the TCP stream sent from `source_port`, in sequence order, retransmissions
// dropped. Throws on a malformed file.
inline std::vector<std::uint8_t> tcp_stream_from_pcapng(const std::string& path,
                                                        std::uint16_t source_port) {
  const auto f = read_file(path);
  bool little = true;
  auto u32 = [&](std::size_t at) {
    if (at + 4 > f.size()) throw std::runtime_error(path + ": truncated block");
    return little ? std::uint32_t{f[at]} | std::uint32_t{f[at + 1]} << 8 |
                        std::uint32_t{f[at + 2]} << 16 | std::uint32_t{f[at + 3]} << 24
                  : std::uint32_t{f[at]} << 24 | std::uint32_t{f[at + 1]} << 16 |
                        std::uint32_t{f[at + 2]} << 8 | std::uint32_t{f[at + 3]};
  };
  auto be16 = [&](const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] << 8 | p[1]); };
  auto be32 = [&](const std::uint8_t* p) {
    return std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 |
           std::uint32_t{p[3]};
  };
  std::map<std::uint32_t, std::vector<std::uint8_t>> segments;  // by TCP sequence number
  std::size_t at = 0;
  while (at + 12 <= f.size()) {
    if (u32(at) == 0x0A0D0D0A) {  // section header: its magic fixes the byte order
      little = f[at + 8] == 0x4D;
    }
    const std::uint32_t type = u32(at);
    const std::uint32_t length = u32(at + 4);
    if (length < 12 || at + length > f.size())
      throw std::runtime_error(path + ": bad block length");
    if (type == 6) {  // enhanced packet block
      const std::uint32_t captured = u32(at + 20);
      const std::uint8_t* p = f.data() + at + 28;
      const std::uint8_t* end = p + captured;
      if (captured >= 14 + 20 + 20 && be16(p + 12) == 0x0800) {
        const std::uint8_t* ip = p + 14;
        const std::size_t ihl = (ip[0] & 0x0F) * 4u;
        const std::size_t ip_total = be16(ip + 2);
        if (ip[9] == 6 && ip + ip_total <= end) {
          const std::uint8_t* tcp = ip + ihl;
          const std::size_t tcp_header = (tcp[12] >> 4) * 4u;
          const std::uint8_t* data = tcp + tcp_header;
          const std::uint8_t* data_end = ip + ip_total;  // Ethernet padding excluded
          if (be16(tcp) == source_port && data < data_end) {
            segments.emplace(be32(tcp + 4), std::vector<std::uint8_t>(data, data_end));
          }
        }
      }
    }
    at += length;
  }
  std::vector<std::uint8_t> stream;
  std::uint32_t next = segments.empty() ? 0 : segments.begin()->first;
  for (const auto& [seq, bytes] : segments) {
    const std::uint32_t skip = seq < next ? next - seq : 0;  // overlap already received
    if (seq + bytes.size() <= next) continue;
    stream.insert(stream.end(), bytes.begin() + static_cast<std::ptrdiff_t>(skip), bytes.end());
    next = seq + static_cast<std::uint32_t>(bytes.size());
  }
  return stream;
}

}  // namespace engrais::testing
