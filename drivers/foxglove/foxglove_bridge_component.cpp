// engrais::FoxgloveBridge: the live view. Serves the graph's topics over the Foxglove WebSocket
// protocol (ros2msg schemas, CDR, as the ROS 2 foxglove_bridge does) and a scene channel of what
// only Engrais knows (points, lines, rows found and predicted, the lane, the robot, the state).
// Nothing is serialised for a channel that no client subscribes to.
#include <algorithm>
#include <memory>

#include "engrais/components/parameter_schema.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/parameter_table.hpp"
#include "engrais/composition/robot_values.hpp"
#include "engrais/foxglove/scene.hpp"
#include "engrais/foxglove/server.hpp"
#include "engrais/recording/cdr_codec.hpp"
#include "engrais/recording/ros2_definitions.hpp"

namespace engrais::drivers {

using composition::Context;

namespace {

constexpr const char* kSceneTopic = "/foxglove/scene";

std::uint64_t nanoseconds(composition::Time t) {
  return static_cast<std::uint64_t>(std::max<std::int64_t>(0, t.count()));
}

struct FoxgloveBridgeSettings {
  foxglove::ServerOptions server;
  double max_queued_mb = 8.0;
  std::vector<std::string> topics;
  bool scene = true;
  double time_period = 0.05;
  foxglove::RobotShape robot;
};

composition::ParameterTable<foxglove::RobotShape> robot_shape_table() {
  using R = foxglove::RobotShape;
  using composition::Range;
  composition::ParameterTable<R> t;
  t.number("length", &R::length, Range::above(0), "m", "the body's length");
  t.number("width", &R::width, Range::above(0), "m", "the body's width");
  t.number("track", &R::track, Range::above(0), "m", "wheel centre to wheel centre");
  t.number("wheel_radius", &R::wheel_radius, Range::above(0), "m", "the wheels' radius");
  t.number("wheel_width", &R::wheel_width, Range::above(0), "m", "the wheels' width");
  return t;
}

const composition::ParameterTable<FoxgloveBridgeSettings>& foxglove_table() {
  static const composition::ParameterTable<FoxgloveBridgeSettings> t = [] {
    using S = FoxgloveBridgeSettings;
    using composition::Range;
    composition::ParameterTable<S> t;
    t.text(
        "address", [](S& s) -> std::string& { return s.server.address; },
        "the address the server listens on (0.0.0.0: every interface)");
    t.integer<std::uint16_t>(
        "port", [](S& s) -> std::uint16_t& { return s.server.port; }, Range::closed(0, 65535), "",
        "its TCP port (0: any free port)");
    t.text(
        "name", [](S& s) -> std::string& { return s.server.name; },
        "the server's name that clients show");
    t.number("max_queued_mb", &S::max_queued_mb, Range::above(0), "MB",
             "a client this far behind loses message data until its queue drains");
    t.integer<std::size_t>(
        "max_client_frame", [](S& s) -> std::size_t& { return s.server.max_client_frame; },
        Range::at_least(1), "bytes", "a larger frame from a client ends its connection");
    t.texts("topics", &S::topics, "the topics served (none: every typed topic of the graph)");
    t.flag("scene", &S::scene, "serve the scene channel /foxglove/scene too");
    t.number("time_period", &S::time_period, Range::above(0), "s",
             "the graph's time is broadcast this often");
    t.block<foxglove::RobotShape>("robot", &S::robot, robot_shape_table(),
                                  "the robot drawn in the scene");
    return t;
  }();
  return t;
}

}  // namespace

class FoxgloveBridge final : public composition::Component {
 public:
  explicit FoxgloveBridge(Context& context) : context_(context) {
    const FoxgloveBridgeSettings settings = foxglove_table().read(context.parameters());
    options_ = settings.server;
    options_.max_queued_bytes = static_cast<std::size_t>(settings.max_queued_mb * 1e6);
    topics_ = settings.topics;
    scene_ = settings.scene;
    time_period_ = composition::from_seconds(settings.time_period);
    robot_ = settings.robot;
  }

  void start() override {
    std::vector<foxglove::ChannelInfo> channels;
    std::vector<composition::Topic*> served;
    for (composition::Topic* topic : context_.graph_topics()) {
      if (!topic->type()) continue;
      if (!topics_.empty() &&
          std::find(topics_.begin(), topics_.end(), topic->name()) == topics_.end())
        continue;
      const std::string type(topic->type()->name);
      channels.push_back(
          {topic->name(), "cdr", type, recording::ros2_message_definition(type), "ros2msg"});
      served.push_back(topic);
    }
    for (const auto& wanted : topics_) {
      if (std::none_of(served.begin(), served.end(),
                       [&](composition::Topic* t) { return t->name() == wanted; }))
        context_.parameters().fail("topics", "the graph has no topic '" + wanted + "'");
    }
    const auto scene_channel = static_cast<std::uint32_t>(channels.size());
    if (scene_)
      channels.push_back({kSceneTopic, "json", "foxglove.SceneUpdate",
                          foxglove::scene_update_json_schema(), "jsonschema"});
    server_ = std::make_unique<foxglove::Server>(options_, std::move(channels));
    context_.logger().info() << "Foxglove live view on ws://" << options_.address << ":"
                             << server_->port() << " (" << served.size() << " topics)";

    for (std::size_t i = 0; i < served.size(); ++i) {
      composition::Topic* topic = served[i];
      auto codec = std::make_shared<recording::CdrCodec>(*topic->type());
      const auto maker = scene_ ? foxglove::scene_makers().find(topic->type()->name)
                                : foxglove::scene_makers().end();
      const foxglove::EntityMaker* draw =
          maker == foxglove::scene_makers().end() ? nullptr : &maker->second;
      const auto channel = static_cast<std::uint32_t>(i);
      topic->add_subscriber([this, codec, channel, draw, scene_channel,
                             name = topic->name()](const std::shared_ptr<const void>& message) {
        if (server_->has_subscribers(channel)) {
          server_->publish(channel, nanoseconds(context_.now()), codec->serialize(message.get()));
        }
        if (draw && server_->has_subscribers(scene_channel)) {
          server_->publish(scene_channel, nanoseconds(context_.now()),
                           foxglove::scene_update((*draw)(message.get(), name, robot_)));
        }
      });
    }
    timer_ = context_.timer(time_period_,
                            [this] { server_->broadcast_time(nanoseconds(context_.now())); });
  }

  void stop() override {
    if (!server_) return;
    context_.cancel_timer(timer_);
    const auto s = server_->stats();
    context_.logger().info() << "Foxglove live view: " << s.messages_sent << " messages, "
                             << s.bytes_sent << " bytes sent, " << s.messages_dropped
                             << " dropped, " << s.clients_refused << " clients refused";
    server_.reset();
  }

  const foxglove::Server* server() const { return server_.get(); }

 private:
  Context& context_;
  foxglove::ServerOptions options_;
  std::vector<std::string> topics_;
  bool scene_ = true;
  composition::Duration time_period_{};
  foxglove::RobotShape robot_;
  std::unique_ptr<foxglove::Server> server_;
  composition::TimerQueue::Id timer_ = 0;
};

}  // namespace engrais::drivers

ENGRAIS_REGISTER_COMPONENT(engrais::drivers::FoxgloveBridge, "engrais::FoxgloveBridge",
                           "Foxglove WebSocket live view of the graph's topics and scene "
                           "(port 8765 on 127.0.0.1 by default)");
ENGRAIS_REGISTER_PARAMETER_TABLE("engrais::FoxgloveBridge", engrais::drivers::foxglove_table)
// The robot drawn in the scene is the graph's.
ENGRAIS_REGISTER_ROBOT_VALUES("engrais::FoxgloveBridge",
                              std::vector<engrais::composition::RobotValue>{
                                  {"body.length", "robot.length"},
                                  {"body.width", "robot.width"},
                                  {"track", "robot.track"},
                                  {"wheel_radius", "robot.wheel_radius"}})
