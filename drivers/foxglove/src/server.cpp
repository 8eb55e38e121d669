#include "engrais/foxglove/server.hpp"

#include <json/json.h>

#include <utility>  // Boost 1.74's asio/awaitable.hpp uses std::exchange without including it

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <chrono>
#include <deque>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace engrais::foxglove {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;

namespace {

constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";
constexpr std::uint8_t kOpMessageData = 0x01;
constexpr std::uint8_t kOpTime = 0x02;

std::string to_json(const Json::Value& v) {
  Json::StreamWriterBuilder w;
  w["indentation"] = "";
  return Json::writeString(w, v);
}

void put_le(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

std::string_view to_std(beast::string_view v) {
  return {v.data(), v.size()};
}

bool offers_subprotocol(std::string_view header) {
  // "a, b, foxglove.websocket.v1": a comma-separated token list.
  std::size_t start = 0;
  while (start <= header.size()) {
    std::size_t end = header.find(',', start);
    if (end == std::string_view::npos) end = header.size();
    std::string_view token = header.substr(start, end - start);
    while (!token.empty() && token.front() == ' ') token.remove_prefix(1);
    while (!token.empty() && token.back() == ' ') token.remove_suffix(1);
    if (token == kSubprotocol) return true;
    start = end + 1;
  }
  return false;
}

class Session;

}  // namespace

// Handlers and sessions point at the core by address: it outlives the I/O thread, and the
// pending handlers it still holds are destroyed with its io_context, before the counters.
struct Server::Core {
  ServerOptions options;
  std::vector<ChannelInfo> channels;
  std::unique_ptr<std::atomic<int>[]> subscribers;  // per channel, over all clients
  std::atomic<int> clients{0};
  std::atomic<std::uint64_t> sent{0}, bytes{0}, dropped{0}, refused{0};
  net::io_context io;
  tcp::acceptor acceptor{io};
  std::vector<std::weak_ptr<Session>> sessions;  // I/O thread only
  std::string session_id;
  std::uint16_t port = 0;
  std::thread thread;

  void accept();
  void for_each_session(const std::function<void(Session&)>& f);
};

namespace {

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, Server::Core* core) : ws_(std::move(socket)), core_(core) {}

  ~Session() {
    if (accepted_) core_->clients.fetch_sub(1);
    for (const auto& [id, channel] : subscriptions_) core_->subscribers[channel].fetch_sub(1);
  }

  void start() {
    // A peer that connects and never completes the handshake does not hold a session for ever.
    beast::get_lowest_layer(ws_).expires_after(std::chrono::seconds(10));
    http::async_read(
        ws_.next_layer(), http_buffer_, request_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_request(ec); });
  }

  void send_message(std::uint32_t channel, std::uint64_t time_ns,
                    const std::shared_ptr<const std::string>& body) {
    if (!accepted_ || closing_) return;
    for (const auto& [id, ch] : subscriptions_) {
      if (ch != channel) continue;
      if (queued_bytes_ > core_->options.max_queued_bytes) {
        core_->dropped.fetch_add(1, std::memory_order_relaxed);
        continue;
      }
      std::string head;
      head.push_back(static_cast<char>(kOpMessageData));
      put_le(head, id, 4);
      put_le(head, time_ns, 8);
      enqueue(true, std::move(head), body);
    }
  }

  void send_time(std::uint64_t time_ns) {
    if (!accepted_ || closing_) return;
    std::string head;
    head.push_back(static_cast<char>(kOpTime));
    put_le(head, time_ns, 8);
    enqueue(true, std::move(head), nullptr);
  }

  void shut() {
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ignored);
    beast::get_lowest_layer(ws_).socket().close(ignored);
  }

 private:
  struct Frame {
    bool binary;
    std::string head;
    std::shared_ptr<const std::string> body;
  };

  void on_request(beast::error_code ec) {
    if (ec || !websocket::is_upgrade(request_) ||
        !offers_subprotocol(to_std(request_[http::field::sec_websocket_protocol]))) {
      core_->refused.fetch_add(1);
      shut();
      return;
    }
    beast::get_lowest_layer(ws_).expires_never();
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& response) {
      response.set(http::field::sec_websocket_protocol, std::string(kSubprotocol));
      response.set(http::field::server, "engrais foxglove bridge");
    }));
    ws_.read_message_max(core_->options.max_client_frame);
    ws_.async_accept(request_,
                     [self = shared_from_this()](beast::error_code e) { self->on_accept(e); });
  }

  void on_accept(beast::error_code ec) {
    if (ec) {
      core_->refused.fetch_add(1);
      return;
    }
    accepted_ = true;
    core_->clients.fetch_add(1);
    Json::Value info;
    info["op"] = "serverInfo";
    info["name"] = core_->options.name;
    info["capabilities"] = Json::Value(Json::arrayValue);
    info["capabilities"].append("time");
    info["supportedEncodings"] = Json::Value(Json::arrayValue);
    info["metadata"] = Json::Value(Json::objectValue);
    info["sessionId"] = core_->session_id;
    send_text(info);
    Json::Value advertise;
    advertise["op"] = "advertise";
    advertise["channels"] = Json::Value(Json::arrayValue);
    for (std::size_t i = 0; i < core_->channels.size(); ++i) {
      const ChannelInfo& c = core_->channels[i];
      Json::Value ch;
      ch["id"] = static_cast<Json::UInt>(i);
      ch["topic"] = c.topic;
      ch["encoding"] = c.encoding;
      ch["schemaName"] = c.schema_name;
      ch["schema"] = c.schema;
      ch["schemaEncoding"] = c.schema_encoding;
      advertise["channels"].append(ch);
    }
    send_text(advertise);
    read();
  }

  void read() {
    ws_.async_read(read_buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->on_read(ec);
    });
  }

  void on_read(beast::error_code ec) {
    if (ec) {
      // A frame above read_message_max, a bad frame or the client leaving: the connection ends.
      if (ec != websocket::error::closed && ec != net::error::eof &&
          ec != net::error::operation_aborted)
        core_->refused.fetch_add(1);
      closing_ = true;
      return;
    }
    const std::string text = beast::buffers_to_string(read_buffer_.data());
    read_buffer_.consume(read_buffer_.size());
    if (!ws_.got_text()) {
      refuse("binary frames are not accepted (this server has no clientPublish capability)");
      return;
    }
    Json::Value message;
    std::string errors;
    Json::CharReaderBuilder builder;
    std::unique_ptr<Json::CharReader> reader(builder.newCharReader());
    if (!reader->parse(text.data(), text.data() + text.size(), &message, &errors) ||
        !message.isObject() || !message["op"].isString()) {
      refuse("text frames must be JSON objects with an \"op\" field");
      return;
    }
    handle(message);
    if (!closing_) read();
  }

  void handle(const Json::Value& message) {
    const std::string op = message["op"].asString();
    if (op == "subscribe" && message["subscriptions"].isArray()) {
      for (const auto& s : message["subscriptions"]) {
        if (!s["id"].isUInt() || !s["channelId"].isUInt()) {
          status(2, "subscribe: id and channelId must be unsigned integers");
          continue;
        }
        const std::uint32_t id = s["id"].asUInt(), channel = s["channelId"].asUInt();
        if (channel >= core_->channels.size()) {
          status(1, "subscribe: unknown channel " + std::to_string(channel));
        } else if (subscriptions_.count(id)) {
          status(1, "subscribe: subscription id " + std::to_string(id) + " is already in use");
        } else {
          subscriptions_[id] = channel;
          core_->subscribers[channel].fetch_add(1);
        }
      }
    } else if (op == "unsubscribe" && message["subscriptionIds"].isArray()) {
      for (const auto& s : message["subscriptionIds"]) {
        auto it = s.isUInt() ? subscriptions_.find(s.asUInt()) : subscriptions_.end();
        if (it == subscriptions_.end()) continue;
        core_->subscribers[it->second].fetch_sub(1);
        subscriptions_.erase(it);
      }
    } else {
      status(1, "unsupported operation '" + op + "'");
    }
  }

  void status(int level, const std::string& text) {
    Json::Value s;
    s["op"] = "status";
    s["level"] = level;
    s["message"] = text;
    send_text(s);
  }

  // A client that breaks the protocol is told why and disconnected; the graph goes on.
  void refuse(const std::string& why) {
    core_->refused.fetch_add(1);
    status(2, why);
    closing_ = true;
    close_reason_ = why.substr(0, 120);  // a close frame's reason must fit in 123 bytes
    if (!writing_) close_now();
  }

  void close_now() {
    ws_.async_close(websocket::close_reason(websocket::close_code::policy_error, close_reason_),
                    [self = shared_from_this()](beast::error_code) { self->shut(); });
  }

  void send_text(const Json::Value& v) { enqueue(false, to_json(v), nullptr); }

  void enqueue(bool binary, std::string head, std::shared_ptr<const std::string> body) {
    queued_bytes_ += head.size() + (body ? body->size() : 0);
    queue_.push_back(Frame{binary, std::move(head), std::move(body)});
    if (!writing_) write_next();
  }

  void write_next() {
    if (queue_.empty()) {
      writing_ = false;
      if (closing_ && !close_reason_.empty()) close_now();
      return;
    }
    writing_ = true;
    Frame& f = queue_.front();
    ws_.binary(f.binary);
    std::array<net::const_buffer, 2> buffers{net::buffer(f.head),
                                             f.body ? net::buffer(*f.body) : net::const_buffer()};
    ws_.async_write(buffers, [self = shared_from_this()](beast::error_code ec, std::size_t n) {
      self->on_write(ec, n);
    });
  }

  void on_write(beast::error_code ec, std::size_t n) {
    const Frame& f = queue_.front();
    queued_bytes_ -= f.head.size() + (f.body ? f.body->size() : 0);
    if (f.body) {
      core_->sent.fetch_add(1, std::memory_order_relaxed);
      core_->bytes.fetch_add(n, std::memory_order_relaxed);
    }
    queue_.pop_front();
    if (ec) {
      writing_ = false;
      closing_ = true;
      queue_.clear();
      queued_bytes_ = 0;
      return;
    }
    write_next();
  }

  websocket::stream<beast::tcp_stream> ws_;
  Server::Core* core_;
  beast::flat_buffer http_buffer_;
  http::request<http::string_body> request_;
  beast::flat_buffer read_buffer_;
  std::map<std::uint32_t, std::uint32_t> subscriptions_;  // subscription id -> channel
  std::deque<Frame> queue_;
  std::size_t queued_bytes_ = 0;
  bool accepted_ = false;
  bool writing_ = false;
  bool closing_ = false;
  std::string close_reason_;
};

}  // namespace

void Server::Core::accept() {
  acceptor.async_accept(io, [this](beast::error_code ec, tcp::socket socket) {
    if (ec) return;  // the acceptor was closed: the server is stopping
    auto session = std::make_shared<Session>(std::move(socket), this);
    std::erase_if(sessions, [](const std::weak_ptr<Session>& s) { return s.expired(); });
    sessions.push_back(session);
    session->start();
    accept();
  });
}

void Server::Core::for_each_session(const std::function<void(Session&)>& f) {
  for (auto& weak : sessions)
    if (auto s = weak.lock()) f(*s);
}

Server::Server(ServerOptions options, std::vector<ChannelInfo> channels)
    : core_(std::make_unique<Core>()) {
  core_->options = std::move(options);
  core_->channels = std::move(channels);
  core_->subscribers = std::make_unique<std::atomic<int>[]>(core_->channels.size());
  core_->session_id = std::to_string(std::chrono::system_clock::now().time_since_epoch() /
                                     std::chrono::milliseconds(1));
  const std::string where = core_->options.address + ":" + std::to_string(core_->options.port);
  try {
    const tcp::endpoint endpoint(net::ip::make_address(core_->options.address),
                                 core_->options.port);
    core_->acceptor.open(endpoint.protocol());
    core_->acceptor.set_option(net::socket_base::reuse_address(true));
    core_->acceptor.bind(endpoint);
    core_->acceptor.listen();
    core_->port = core_->acceptor.local_endpoint().port();
  } catch (const std::exception& e) {
    throw std::runtime_error("foxglove bridge: cannot listen on " + where + ": " + e.what());
  }
  core_->accept();
  core_->thread = std::thread([core = core_.get()] { core->io.run(); });
}

Server::~Server() {
  net::post(core_->io, [core = core_.get()] {
    beast::error_code ignored;
    core->acceptor.close(ignored);
    core->for_each_session([](Session& s) { s.shut(); });
  });
  // Let the closes run, then stop whatever is still pending (a client that does not answer).
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  core_->io.stop();
  core_->thread.join();
}

std::uint16_t Server::port() const {
  return core_->port;
}

bool Server::has_subscribers(std::uint32_t channel) const {
  return channel < core_->channels.size() &&
         core_->subscribers[channel].load(std::memory_order_relaxed) > 0;
}

bool Server::has_clients() const {
  return core_->clients.load(std::memory_order_relaxed) > 0;
}

std::size_t Server::client_count() const {
  return static_cast<std::size_t>(core_->clients.load());
}

void Server::publish(std::uint32_t channel, std::uint64_t time_ns, std::string_view payload) {
  if (!has_subscribers(channel)) return;
  auto body = std::make_shared<const std::string>(payload);
  net::post(core_->io, [core = core_.get(), channel, time_ns, body] {
    core->for_each_session([&](Session& s) { s.send_message(channel, time_ns, body); });
  });
}

void Server::broadcast_time(std::uint64_t time_ns) {
  if (!has_clients()) return;
  net::post(core_->io, [core = core_.get(), time_ns] {
    core->for_each_session([&](Session& s) { s.send_time(time_ns); });
  });
}

ServerStats Server::stats() const {
  return {core_->sent.load(), core_->bytes.load(), core_->dropped.load(), core_->refused.load()};
}

}  // namespace engrais::foxglove
