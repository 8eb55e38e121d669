// CoLa B framing and LMDscandata parsing on the real TiM captures (tests/drivers/data).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "engrais/sick_tim/cola_b.hpp"
#include "support/pcapng.hpp"

namespace engrais::sick_tim {
namespace {

const std::string kCapture =
    std::string(ENGRAIS_DRIVERS_TEST_DATA) + "/sick_scan_xd_tim7xx_16scans_cola_b.pcapng";

std::vector<Bytes> frames_of(std::span<const std::uint8_t> stream, std::size_t chunk,
                             std::vector<std::string>* errors = nullptr) {
  FrameParser p;
  std::vector<Bytes> out;
  for (std::size_t i = 0; i < stream.size(); i += chunk) {
    p.feed(stream.subspan(i, std::min(chunk, stream.size() - i)));
    while (auto f = p.next()) out.push_back(std::move(*f));
    if (errors) {
      for (auto& e : p.take_errors()) errors->push_back(e);
    }
  }
  return out;
}

TEST(ColaB, CommandFramesMatchTheStartupLog) {
  // Lengths and CRC bytes printed by sick_scan in sick_scan_xd_tim5xx_startup_sequence.txt.
  const auto run = encode_command("sMN Run");
  EXPECT_EQ(Bytes(run.begin(), run.begin() + 8), (Bytes{2, 2, 2, 2, 0, 0, 0, 7}));
  EXPECT_EQ(run.back(), 0x19);
  const auto commands = start_commands();
  ASSERT_EQ(commands.size(), 4u);
  EXPECT_EQ(commands[0][7], 23);  // sMN SetAccessMode 03 F4 72 47 44
  EXPECT_EQ(commands[0].back(), 0xB3);
  EXPECT_EQ(commands[1].back(), 0x68);  // sMN LMCstartmeas, length 16
  EXPECT_EQ(commands[1][7], 16);
  EXPECT_EQ(commands[3][7], 17);  // sEN LMDscandata 01
  EXPECT_EQ(commands[3].back(), 0x33);
  EXPECT_EQ(encode_command("sRN FirmwareVersion").back(), 0x24);
}

TEST(ColaB, TheCaptureHoldsSixteenValidScanFrames) {
  const auto stream = testing::tcp_stream_from_pcapng(kCapture, 2112);
  EXPECT_EQ(stream.size(), 16u * 3374u);
  std::vector<std::string> errors;
  const auto frames = frames_of(stream, 1460, &errors);  // TCP-sized chunks
  ASSERT_EQ(frames.size(), 16u);
  EXPECT_TRUE(errors.empty()) << errors.front();
  std::size_t values = 0, invalid = 0;
  std::uint16_t lo = 0xFFFF, hi = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    ASSERT_EQ(frames[i].size(), 3365u);
    const ScanTelegram t = parse_scan(frames[i]);
    EXPECT_EQ(t.version, 1);
    EXPECT_EQ(t.device_number, 1);
    EXPECT_EQ(t.serial_number, 18480390u);
    EXPECT_EQ(t.scan_counter, 44981 + i);
    EXPECT_EQ(t.scan_frequency, 1500u);
    EXPECT_EQ(t.measurement_frequency, 162u);
    ASSERT_EQ(t.channels16.size(), 2u);
    EXPECT_EQ(t.channels16[0].content, "DIST1");
    EXPECT_EQ(t.channels16[1].content, "RSSI1");
    const Channel16& d = *t.find("DIST1");
    EXPECT_EQ(d.scale, 1.0f);
    EXPECT_EQ(d.offset, 0.0f);
    EXPECT_EQ(d.start_angle, -450000);
    EXPECT_EQ(d.angular_step, 3333);
    ASSERT_EQ(d.data.size(), 811u);
    for (auto v : d.data) {
      ++values;
      if (v <= 2) {
        ++invalid;
      } else {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  // The capture README's figures, derived by data/count_dist1.py, which shares no code with the
  // driver (CTest runs it as sick_capture_counts_by_independent_decoder).
  EXPECT_EQ(values, 12976u);
  EXPECT_EQ(invalid, 178u);
  EXPECT_EQ(lo, 138);
  EXPECT_EQ(hi, 2909);
}

TEST(ColaB, ConvertsATelegramToALaserScan) {
  const auto frames = frames_of(testing::tcp_stream_from_pcapng(kCapture, 2112), 4096);
  ASSERT_FALSE(frames.empty());
  const ScanTelegram t = parse_scan(frames[0]);
  const Scan s = to_scan(t);
  constexpr double kDeg = std::numbers::pi / 180.0;
  EXPECT_NEAR(s.angle_min, -135.0 * kDeg, 1e-6);
  EXPECT_NEAR(s.angle_increment, 0.3333 * kDeg, 1e-7);
  EXPECT_NEAR(s.angle_max, (-135.0 + 810 * 0.3333) * kDeg, 1e-5);
  EXPECT_NEAR(s.scan_time, 1.0 / 15.0, 1e-6);
  EXPECT_NEAR(s.time_increment, 1.0 / 16200.0, 1e-9);
  ASSERT_EQ(s.ranges.size(), 811u);
  ASSERT_EQ(s.intensities.size(), 811u);
  const Channel16& d = *t.find("DIST1");
  for (std::size_t i = 0; i < 811; ++i) {
    if (d.data[i] <= 2) {
      EXPECT_TRUE(std::isinf(s.ranges[i]) && s.ranges[i] > 0) << i;
    } else {
      EXPECT_FLOAT_EQ(s.ranges[i], d.data[i] / 1000.0f) << i;
    }
  }
}

TEST(ColaB, CorruptFramesAreReportedAndSkipped) {
  auto stream = testing::tcp_stream_from_pcapng(kCapture, 2112);
  stream[3374 * 2 + 500] ^= 0x01;                                      // a flipped bit in frame 3
  stream.insert(stream.begin() + 3374 * 5, {0x41, 0x42, 0x02, 0x02});  // garbage between frames
  std::vector<std::string> errors;
  const auto frames = frames_of(stream, 777, &errors);
  EXPECT_EQ(frames.size(), 15u);
  ASSERT_FALSE(errors.empty());
  EXPECT_TRUE(std::any_of(errors.begin(), errors.end(), [](const std::string& e) {
    return e.find("checksum mismatch") != std::string::npos;
  }));
  EXPECT_TRUE(std::any_of(errors.begin(), errors.end(), [](const std::string& e) {
    return e.find("outside a CoLa B frame") != std::string::npos;
  }));

  // A truncated stream holds its partial frame back.
  FrameParser p;
  p.feed(std::span(stream).first(3000));
  EXPECT_FALSE(p.next());
  EXPECT_EQ(p.buffered(), 3000u);
}

TEST(ColaB, WrongOrShortTelegramsThrowAClearError) {
  const auto frames = frames_of(testing::tcp_stream_from_pcapng(kCapture, 2112), 4096);
  ASSERT_FALSE(frames.empty());
  const std::string reply = "sEA LMDscandata \x01";
  try {
    parse_scan(Bytes(reply.begin(), reply.end()));
    FAIL() << "no throw";
  } catch (const TelegramError& e) {
    EXPECT_NE(std::string(e.what()).find("not a scan telegram: 'sEA LMDscandata"),
              std::string::npos)
        << e.what();
  }
  const Bytes cut(frames[0].begin(), frames[0].begin() + 1000);
  try {
    parse_scan(cut);
    FAIL() << "no throw";
  } catch (const TelegramError& e) {
    EXPECT_NE(std::string(e.what()).find("data of channel DIST1"), std::string::npos) << e.what();
  }
}

TEST(ColaB, RandomCorruptionNeverCrashes) {
  const auto clean = testing::tcp_stream_from_pcapng(kCapture, 2112);
  std::mt19937_64 rng(7);
  for (int round = 0; round < 20; ++round) {
    auto s = clean;
    std::uniform_int_distribution<std::size_t> at(0, s.size() - 1);
    for (int k = 0; k < 5; ++k) s[at(rng)] = static_cast<std::uint8_t>(rng());
    const auto frames = frames_of(s, 1 + rng() % 3000);
    EXPECT_LE(frames.size(), 16u);
    for (const auto& f : frames) {
      try {
        to_scan(parse_scan(f));
      } catch (const TelegramError&) {
      }
    }
  }
}

}  // namespace
}  // namespace engrais::sick_tim
