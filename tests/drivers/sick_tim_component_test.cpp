// engrais::SickTim end to end: a replay server on 127.0.0.1 plays the captured telegrams.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <thread>

#include "engrais/msgs/sensor_msgs.hpp"
#include "engrais/sick_tim/cola_b.hpp"
#include "support/component_rig.hpp"
#include "support/pcapng.hpp"

namespace engrais {
namespace {

using sensor_msgs::msg::LaserScan;

// One-connection TCP server on loopback: reads the client's commands, then sends `stream` in
// uneven chunks and closes. With `hold_at`, it stops after that many bytes until release().
class ReplayServer {
 public:
  explicit ReplayServer(std::vector<std::uint8_t> stream, std::size_t hold_at = SIZE_MAX,
                        std::uint16_t port = 0)
      : stream_(std::move(stream)), hold_at_(hold_at) {
    listener_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    const int yes = 1;
    ::setsockopt(listener_, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(port);  // 0: any free port
    if (::bind(listener_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
        ::listen(listener_, 1) != 0) {
      throw std::runtime_error("replay server: cannot listen on 127.0.0.1");
    }
    socklen_t len = sizeof a;
    ::getsockname(listener_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { serve(); });
  }
  ~ReplayServer() {
    stop_ = true;
    thread_.join();
    ::close(listener_);
  }
  std::uint16_t port() const { return port_; }
  void release() { released_ = true; }
  std::vector<std::uint8_t> received() {
    std::lock_guard lock(mutex_);
    return received_;
  }

 private:
  void serve() {
    pollfd p{listener_, POLLIN, 0};
    while (!stop_ && ::poll(&p, 1, 20) == 0) {
    }
    if (stop_) return;
    const int fd = ::accept(listener_, nullptr, nullptr);
    // The four start commands: 4 frames of 9 + payload bytes.
    const std::size_t expected = 4 * 9 + 23 + 16 + 7 + 17;
    std::vector<std::uint8_t> got;
    std::uint8_t buf[512];
    pollfd c{fd, POLLIN, 0};
    while (!stop_ && got.size() < expected && ::poll(&c, 1, 2000) > 0) {
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n <= 0) break;
      got.insert(got.end(), buf, buf + n);
    }
    {
      std::lock_guard lock(mutex_);
      received_ = got;
    }
    std::size_t at = 0, chunk = 700;
    while (!stop_ && at < stream_.size()) {
      if (at >= hold_at_ && !released_) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      // The hold may lie past the end (no hold): the last chunk stops at the stream's end.
      const std::size_t limit = std::min(at < hold_at_ ? hold_at_ : stream_.size(), stream_.size());
      const std::size_t n = std::min(chunk, limit - at);
      if (::send(fd, stream_.data() + at, n, MSG_NOSIGNAL) <= 0) break;
      at += n;
      chunk = chunk * 7 % 3001 + 1;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    ::close(fd);
  }

  std::vector<std::uint8_t> stream_;
  std::size_t hold_at_;
  std::atomic<bool> released_{false};
  int listener_ = -1;
  std::uint16_t port_ = 0;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::vector<std::uint8_t> received_;
};

std::vector<std::uint8_t> capture() {
  return testing::tcp_stream_from_pcapng(
      std::string(ENGRAIS_DRIVERS_TEST_DATA) + "/sick_scan_xd_tim7xx_16scans_cola_b.pcapng", 2112);
}

TEST(SickTimComponent, PublishesTheReplayedScansAndSkipsACorruptOne) {
  auto stream = capture();
  stream[3374 * 4 + 100] ^= 0xFF;  // frame 5: bad checksum
  const std::string reply = "sEA LMDscandata \x01";
  const auto ack = sick_tim::encode_command(reply);
  stream.insert(stream.begin(), ack.begin(), ack.end());  // the scanner's answer comes first
  ReplayServer server(stream);

  testing::ComponentRig rig;
  std::vector<std::shared_ptr<const LaserScan>> scans;
  rig.context("listener")
      .subscribe<LaserScan>("/back/scan",
                            [&](const std::shared_ptr<const LaserScan>& m) { scans.push_back(m); });
  auto lidar = rig.make("engrais::SickTim", "lidar_back",
                        "{host: 127.0.0.1, port: " + std::to_string(server.port()) +
                            ", frame_id: sick_back_link, range_max: 10.0}",
                        {{"scan", "/back/scan"}});
  lidar->start();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (scans.size() < 15 && std::chrono::steady_clock::now() < deadline) {
    rig.run_for(std::chrono::milliseconds(5));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  lidar->stop();

  // The client sent the start-up commands of the log, in CoLa B.
  std::vector<std::uint8_t> expected;
  for (const auto& c : sick_tim::start_commands())
    expected.insert(expected.end(), c.begin(), c.end());
  EXPECT_EQ(server.received(), expected);

  ASSERT_EQ(scans.size(), 15u);
  const LaserScan& s = *scans.front();
  EXPECT_EQ(s.header().frame_id(), "sick_back_link");
  EXPECT_NEAR(s.angle_min(), -135.0 * std::numbers::pi / 180.0, 1e-6);
  EXPECT_NEAR(s.angle_increment(), 0.3333 * std::numbers::pi / 180.0, 1e-7);
  EXPECT_FLOAT_EQ(s.range_max(), 10.0f);
  ASSERT_EQ(s.ranges().size(), 811u);
  EXPECT_EQ(s.intensities().size(), 811u);
  std::size_t inf = 0;
  for (float r : s.ranges()) {
    if (std::isinf(r)) {
      ++inf;
    } else {
      EXPECT_GE(r, 0.138f);
      EXPECT_LE(r, 2.909f);
    }
  }
  EXPECT_LT(inf, 811u);
  EXPECT_TRUE(rig.log->contains("checksum mismatch")) << "corrupt frame not reported";
  // The scanner closing the connection is a warning, not a crash.
  rig.run_for(std::chrono::milliseconds(50));
}

TEST(SickTimComponent, ScansHeldUpOnTheWayAreDroppedNotStampedNow) {
  // Two scans, then two seconds of silence, then the other fourteen at once: by the scanner's
  // clock those were taken 0.13 to 1 s after the first, so each arrives at least 1 s late.
  ReplayServer server(capture(), 2 * 3374);
  testing::ComponentRig rig;
  std::vector<std::shared_ptr<const LaserScan>> scans;
  rig.context("listener")
      .subscribe<LaserScan>("/scan",
                            [&](const std::shared_ptr<const LaserScan>& m) { scans.push_back(m); });
  auto lidar = rig.make("engrais::SickTim", "lidar",
                        "{host: 127.0.0.1, port: " + std::to_string(server.port()) + "}");
  lidar->start();
  auto run_until = [&](auto done) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (!done() && std::chrono::steady_clock::now() < deadline) {
      rig.run_for(std::chrono::milliseconds(5));
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  };
  run_until([&] { return scans.size() >= 2; });
  ASSERT_EQ(scans.size(), 2u);
  rig.run_for(std::chrono::seconds(2));
  server.release();
  for (int i = 0; i < 300; ++i) {  // at least 0.3 s of real time for the rest of the stream
    rig.run_for(std::chrono::milliseconds(5));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  lidar->stop();
  EXPECT_EQ(scans.size(), 2u) << "late scans were published";
  EXPECT_TRUE(rig.log->contains("dropped scans that arrived more than one scan period late"));
  EXPECT_TRUE(rig.log->contains("and 14 late scans"));
}

std::string log_text(const composition::MemorySink& log) {
  std::string text;
  for (const auto& e : log.entries()) text += e.source + ": " + e.text + "\n";
  return text;
}

// A board boots before its scanner: start() does not fail, the absent scanner is named once in a
// warning and retried with a growing delay, and its scans flow as soon as it answers.
TEST(SickTimComponent, AbsentScannerIsRetriedUntilItAppears) {
  // A port nobody listens on yet: bind one, then close it.
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  const std::uint16_t port = ntohs(a.sin_port);
  ::close(s);

  testing::ComponentRig rig;
  std::vector<std::shared_ptr<const LaserScan>> scans;
  rig.context("listener")
      .subscribe<LaserScan>("/front/scan",
                            [&](const std::shared_ptr<const LaserScan>& m) { scans.push_back(m); });
  auto lidar = rig.make("engrais::SickTim", "lidar_front",
                        "{host: 127.0.0.1, port: " + std::to_string(port) +
                            ", connect_timeout: 0.5, reconnect_period: 0.05, "
                            "reconnect_max_period: 0.2}",
                        {{"scan", "/front/scan"}});
  ASSERT_NO_THROW(lidar->start());
  rig.run_for(std::chrono::milliseconds(700));  // attempts at 0, 0.05, 0.15, 0.35, 0.55 s
  EXPECT_TRUE(rig.log->contains("SICK TiM unreachable: 127.0.0.1:" + std::to_string(port)))
      << log_text(*rig.log);
  EXPECT_TRUE(rig.log->contains("retrying in 0.05 s, then backing off to every 0.2 s"));
  EXPECT_TRUE(scans.empty());

  auto stream = capture();
  const auto ack = sick_tim::encode_command("sEA LMDscandata \x01");
  stream.insert(stream.begin(), ack.begin(), ack.end());
  ReplayServer server(stream, SIZE_MAX, port);  // the scanner comes up
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (scans.empty() && std::chrono::steady_clock::now() < deadline) {
    rig.run_for(std::chrono::milliseconds(5));
  }
  lidar->stop();
  EXPECT_FALSE(scans.empty()) << log_text(*rig.log);
  EXPECT_TRUE(rig.log->contains("connected to 127.0.0.1:" + std::to_string(port) + " after "))
      << log_text(*rig.log);
}

TEST(SickTimComponent, RequiresAHost) {
  testing::ComponentRig rig;
  EXPECT_THROW(rig.make("engrais::SickTim", "lidar", "{port: 2112}"), std::exception);
}

}  // namespace
}  // namespace engrais
