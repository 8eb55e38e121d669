#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace engrais::foxglove {

// One advertised channel of the Foxglove WebSocket protocol (v1).
struct ChannelInfo {
  std::string topic;
  std::string encoding;         // "cdr" (ROS 2) or "json"
  std::string schema_name;      // "sensor_msgs/msg/LaserScan", "foxglove.SceneUpdate"
  std::string schema;           // the .msg text, or a JSON Schema
  std::string schema_encoding;  // "ros2msg" or "jsonschema"
};

struct ServerOptions {
  std::string address = "127.0.0.1";
  std::uint16_t port = 8765;  // 0: any free port (tests)
  std::string name = "engrais";
  // A client that falls this far behind loses message data (never control messages) until its
  // queue drains, so a slow viewer cannot grow the robot's memory.
  std::size_t max_queued_bytes = 8u << 20;
  std::size_t max_client_frame = 64u << 10;  // larger frames from a client end its connection
};

struct ServerStats {
  std::uint64_t messages_sent = 0;
  std::uint64_t bytes_sent = 0;
  std::uint64_t messages_dropped = 0;
  std::uint64_t clients_refused = 0;  // bad handshakes and clients that broke the protocol
};

// A server of the Foxglove WebSocket protocol on Boost.Beast, with its own I/O thread. The
// channels are fixed when it starts (a graph's topics do not change while it runs). publish()
// is called from the executor's thread and returns at once; with no subscriber on the channel it
// is one relaxed atomic load, so an idle live view costs the graph nothing.
class Server {
 public:
  // Binds and listens; throws std::runtime_error naming the address and port when it cannot.
  Server(ServerOptions options, std::vector<ChannelInfo> channels);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  std::uint16_t port() const;
  bool has_subscribers(std::uint32_t channel) const;
  bool has_clients() const;
  std::size_t client_count() const;
  // Channel ids are indexes into the constructor's vector.
  void publish(std::uint32_t channel, std::uint64_t time_ns, std::string_view payload);
  // The server's clock (the graph clock): Foxglove then plays virtual time as it runs.
  void broadcast_time(std::uint64_t time_ns);
  ServerStats stats() const;

  struct Core;

 private:
  std::unique_ptr<Core> core_;
};

}  // namespace engrais::foxglove
