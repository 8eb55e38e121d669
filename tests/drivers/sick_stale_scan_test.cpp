// A corrupted CoLa B length and a held-up burst of scans: the parser waits for at most what a TiM
// can send, and scans that arrive more than a scan period late are told apart from fresh ones.
#include <gtest/gtest.h>

#include "engrais/sick_tim/cola_b.hpp"
#include "engrais/sick_tim/scan_clock.hpp"
#include "support/pcapng.hpp"

namespace engrais::sick_tim {
namespace {

using std::chrono::milliseconds;
using Time = ScanClock::Time;

constexpr std::size_t kFrame = 3374;  // bytes of one captured frame: 8 + 3365 + 1
const auto kPeriod = std::chrono::microseconds(66'667);  // 15 Hz

std::vector<std::uint8_t> capture() {
  return testing::tcp_stream_from_pcapng(
      std::string(ENGRAIS_DRIVERS_TEST_DATA) + "/sick_scan_xd_tim7xx_16scans_cola_b.pcapng", 2112);
}

TEST(ColaBFrameBound, ACorruptedLengthByteCostsOneFrameNotTheRestOfTheStream) {
  auto stream = capture();
  ASSERT_EQ(stream.size(), 16 * kFrame);
  stream[kFrame + 5] = 0x0F;  // frame 2 now claims 0x000F0D25 = 986,405 bytes
  FrameParser parser;
  std::size_t frames = 0, most_buffered = 0;
  for (std::size_t i = 0; i < stream.size(); i += 1460) {
    parser.feed(std::span(stream).subspan(i, std::min<std::size_t>(1460, stream.size() - i)));
    most_buffered = std::max(most_buffered, parser.buffered());
    while (parser.next()) ++frames;
  }
  EXPECT_EQ(frames, 15u);
  EXPECT_LE(most_buffered, kMaxTimPayload + 9 + 1460);
  bool reported = false;
  for (const auto& e : parser.take_errors())
    reported |= e.find("impossible length 986405") != std::string::npos;
  EXPECT_TRUE(reported);
}

TEST(ColaBFrameBound, TheLargestRealTelegramStillFits) {
  const auto stream = capture();
  FrameParser parser;
  parser.feed(stream);
  const auto frame = parser.next();
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->size(), 3365u);
  EXPECT_LT(frame->size(), kMaxTimPayload / 2);
}

// Scanner time of scan k at 15 Hz, starting 12 s after its start-up.
std::uint32_t device_us(int k) {
  return static_cast<std::uint32_t>(12'000'000 + std::int64_t{k} * 66'667);
}

TEST(ScanClock, ASteadyStreamIsNeverStaleAndStampedByTheScannerClock) {
  ScanClock clock;
  const Time start = std::chrono::seconds(1000);
  for (int k = 0; k < 900; ++k) {  // one minute, delays between 2 and 6 ms
    const Time arrival = start + std::chrono::microseconds(k * 66'667) + milliseconds(2 + k % 5);
    const auto v = clock.on_scan(arrival, device_us(k), kPeriod);
    EXPECT_FALSE(v.stale) << k;
    EXPECT_LE(v.age, milliseconds(4));
    EXPECT_LE(v.stamp, arrival);
  }
}

TEST(ScanClock, AHeldUpBurstIsStaleButTheScansAfterItAreNot) {
  // The reported fault: 19.5 s without scans, then the ~291 held-up scans in one read.
  ScanClock clock;
  const Time start = std::chrono::seconds(1000);
  auto arrival = [&](int k) {
    return start + std::chrono::microseconds(k * 66'667) + milliseconds(3);
  };
  for (int k = 0; k < 30; ++k) ASSERT_FALSE(clock.on_scan(arrival(k), device_us(k), kPeriod).stale);
  const Time burst = arrival(30 + 292);
  int fresh = 0;
  for (int k = 30; k <= 30 + 292; ++k) {
    const auto v = clock.on_scan(burst, device_us(k), kPeriod);
    if (!v.stale) {
      ++fresh;
      // Only the scan due now and the one due a period ago (less the allowance for drift).
      EXPECT_GE(k, 30 + 291);
    } else {
      EXPECT_GT(v.age, kPeriod);
    }
  }
  EXPECT_GE(fresh, 1);
  EXPECT_LE(fresh, 2);
  for (int k = 323; k < 400; ++k)
    EXPECT_FALSE(clock.on_scan(arrival(k), device_us(k), kPeriod).stale) << k;
}

TEST(ScanClock, AScannerCrystalSlowerThanTheHostsDoesNotAgeFreshScans) {
  // 500 ppm slow for an hour: without the creep every scan would be stale after two minutes.
  ScanClock clock;
  const Time start = std::chrono::seconds(1000);
  for (int k = 0; k < 54'000; ++k) {
    const Time arrival =
        start + std::chrono::microseconds(static_cast<std::int64_t>(k * 66'667.0 * 1.0005));
    ASSERT_FALSE(clock.on_scan(arrival, device_us(k), kPeriod).stale) << k;
  }
}

TEST(ScanClock, ARestartedOrWrappedScannerClockIsNotMistakenForAge) {
  ScanClock clock;
  const Time start = std::chrono::seconds(1000);
  // Across the 32-bit wrap of the microsecond counter.
  const std::uint32_t near_wrap = 0xFFFFFFFFu - 200'000;
  for (int k = 0; k < 10; ++k) {
    const auto v = clock.on_scan(start + std::chrono::microseconds(k * 66'667),
                                 near_wrap + static_cast<std::uint32_t>(k * 66'667), kPeriod);
    EXPECT_FALSE(v.stale) << k;
  }
  // The scanner restarts: its clock goes back to 0 while the host's goes on.
  const auto v = clock.on_scan(start + std::chrono::seconds(5), 1000, kPeriod);
  EXPECT_FALSE(v.stale);
  EXPECT_EQ(v.age, milliseconds(0));
}

TEST(ScanClock, ALastingLongerDelayIsAcceptedAfterASecond) {
  // Every scan 200 ms later from some point on (another network path): stale at first, then the
  // mapping starts over instead of dropping every scan for ever.
  ScanClock clock;
  const Time start = std::chrono::seconds(1000);
  int stale = 0;
  for (int k = 0; k < 100; ++k) {
    const Time arrival =
        start + std::chrono::microseconds(k * 66'667) + milliseconds(k >= 20 ? 200 : 0);
    stale += clock.on_scan(arrival, device_us(k), kPeriod).stale ? 1 : 0;
  }
  EXPECT_GT(stale, 10);
  EXPECT_LT(stale, 20);
}

}  // namespace
}  // namespace engrais::sick_tim
