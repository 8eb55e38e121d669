// Cost of recording a message to MCAP (CDR serialisation and the chunked writer) and throughput
// of the Foxglove bridge's server with one WebSocket client on loopback.
#include <benchmark/benchmark.h>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include <atomic>
#include <filesystem>
#include <random>
#include <thread>

#include "engrais/composition/type_support.hpp"
#include "engrais/foxglove/server.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/msgs/sensor_msgs.hpp"
#include "engrais/recording/cdr_codec.hpp"
#include "engrais/recording/mcap_writer.hpp"
#include "engrais/recording/ros2_definitions.hpp"

namespace {

using namespace engrais;

sensor_msgs::msg::LaserScan make_scan() {
  sensor_msgs::msg::LaserScan scan;
  scan.header().frame_id("sick_front_link");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> range(0.1f, 4.0f);
  std::vector<float> ranges(360);
  for (auto& r : ranges) r = range(rng);
  scan.ranges(ranges);
  return scan;
}

engrais_msgs::msg::RowSelection make_selection() {
  engrais_msgs::msg::RowSelection s;
  s.header().frame_id("base_link");
  s.lines().resize(4);
  s.points().resize(150);
  s.status(engrais_msgs::msg::RowSelection_Constants::TRACKING);
  return s;
}

template <class T>
void record(benchmark::State& state, const T& message) {
  const auto path = std::filesystem::temp_directory_path() / "engrais_bench_record.mcap";
  recording::McapWriter writer(path);
  const auto& type = composition::type_support_for<T>();
  const auto schema =
      writer.add_schema(type.name, "ros2msg", recording::ros2_message_definition(type.name));
  const auto channel = writer.add_channel(schema, "/bench", "cdr", {});
  recording::CdrCodec codec(type);
  std::uint64_t t = 0;
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string_view cdr = codec.serialize(&message);
    writer.write_message(channel, t, t, cdr.data(), cdr.size());
    t += 25'000'000;
    bytes = cdr.size();
  }
  writer.close();
  state.counters["cdr_bytes"] = static_cast<double>(bytes);
  state.counters["file_bytes_per_msg"] =
      static_cast<double>(writer.bytes_written()) / static_cast<double>(state.iterations());
  std::filesystem::remove(path);
}

void BM_RecordLaserScan(benchmark::State& state) {
  record(state, make_scan());
}
BENCHMARK(BM_RecordLaserScan);

void BM_RecordRowSelection(benchmark::State& state) {
  record(state, make_selection());
}
BENCHMARK(BM_RecordRowSelection);

// A publish() on a channel nobody subscribes to: what an idle live view costs per message.
void BM_BridgePublishNoClient(benchmark::State& state) {
  foxglove::Server server({"127.0.0.1", 0},
                          {{"/front/scan", "cdr", "sensor_msgs/msg/LaserScan", "", "ros2msg"}});
  const std::string payload(1500, 'x');
  for (auto _ : state) server.publish(0, 1, payload);
}
BENCHMARK(BM_BridgePublishNoClient);

// Scans (1.5 kB of CDR) published as fast as the client reads them: the client subscribes, the
// benchmark publishes in bursts of 256 and waits until they have all arrived.
void BM_BridgeThroughputOneClient(benchmark::State& state) {
  namespace net = boost::asio;
  namespace websocket = boost::beast::websocket;
  foxglove::ServerOptions options{"127.0.0.1", 0};
  options.max_queued_bytes = 64u << 20;  // measure delivery, not the slow-client drop
  foxglove::Server server(options,
                          {{"/front/scan", "cdr", "sensor_msgs/msg/LaserScan", "", "ros2msg"}});
  std::atomic<std::uint64_t> received{0};
  std::atomic<bool> done{false};
  std::thread client([&] {
    net::io_context io;
    websocket::stream<net::ip::tcp::socket> ws(io);
    ws.next_layer().connect({net::ip::make_address("127.0.0.1"), server.port()});
    ws.set_option(websocket::stream_base::decorator([](websocket::request_type& r) {
      r.set(boost::beast::http::field::sec_websocket_protocol, "foxglove.websocket.v1");
    }));
    ws.handshake("127.0.0.1", "/");
    ws.text(true);
    ws.write(
        net::buffer(std::string(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":0}]})")));
    boost::beast::flat_buffer buffer;
    boost::system::error_code ec;
    while (!done.load()) {
      ws.read(buffer, ec);
      if (ec) break;
      if (ws.got_binary()) received.fetch_add(1);
      buffer.consume(buffer.size());
    }
  });
  while (!server.has_subscribers(0)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const std::string payload(1500, 'x');
  std::uint64_t sent = 0;
  for (auto _ : state) {
    for (int i = 0; i < 256; ++i) server.publish(0, ++sent, payload);
    while (received.load() < sent) std::this_thread::yield();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(sent));
  state.SetBytesProcessed(static_cast<std::int64_t>(sent * payload.size()));
  done.store(true);
  server.publish(0, ++sent, payload);  // wakes the client's read
  client.join();
}
BENCHMARK(BM_BridgeThroughputOneClient)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
