#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <string_view>

#include "engrais/composition/bus.hpp"
#include "engrais/composition/logger.hpp"
#include "engrais/composition/parameters.hpp"
#include "engrais/composition/services.hpp"

namespace engrais::composition {

template <class T>
class Publisher {
 public:
  Publisher() = default;
  explicit Publisher(const Topic* topic) : topic_(topic) {}

  // The message is shared, never copied, by every local subscriber.
  void publish(std::shared_ptr<const T> message) const {
    if (topic_) topic_->publish(std::move(message));
  }
  void publish(T message) const { publish(std::make_shared<const T>(std::move(message))); }
  const std::string& topic() const { return topic_->name(); }
  bool has_local_subscribers() const { return topic_ && topic_->has_local_subscribers(); }

 private:
  const Topic* topic_ = nullptr;
};

// Everything a component may touch: its name, parameters, topics by port name (remapped by the
// graph file), timers and the graph clock, a logger and a seed. Components never see the transport.
class Context {
 public:
  struct Config {
    std::string name;
    std::string type;
    std::string origin;  // "graph.yaml:12" for error messages
    Parameters parameters;
    // Where a port that is not remapped resolves ("/a/b" or empty for the root).
    std::string topic_namespace;
    std::map<std::string, std::string> remaps;         // port -> absolute topic
    std::map<std::string, std::string> remap_origins;  // port -> "file:line:col"
    std::uint64_t graph_seed = 0;
    std::shared_ptr<LogSink> log_sink;
    Services services;  // the front end's (services.hpp); none for engrais-host
  };

  Context(Config config, Bus& bus);

  const std::string& name() const { return config_.name; }
  const std::string& origin() const { return config_.origin; }
  const Parameters& parameters() const { return config_.parameters; }

  // A port name is remapped by the graph file; unmapped relative names become "NAMESPACE/name"
  // (the root's: "/name").
  std::string resolve(std::string_view port) const;
  // After construction: a remapped port the component never used is a misspelt port, which
  // would otherwise leave the real port on its default topic in silence. Throws a GraphError.
  void check_all_remaps_used() const;
  // Each port the component has used so far, with its topic.
  std::map<std::string, std::string> port_topics() const;

  template <class T>
  Publisher<T> publisher(std::string_view port) {
    const Topic& topic = bus_->declare(resolve(port), type_support_for<T>(), config_.name,
                                       Endpoint::kPublisher, config_.origin);
    return Publisher<T>(&topic);
  }

  template <class T>
  void subscribe(std::string_view port,
                 std::function<void(const std::shared_ptr<const T>&)> callback) {
    Topic& topic = bus_->declare(resolve(port), type_support_for<T>(), config_.name,
                                 Endpoint::kSubscriber, config_.origin);
    topic.add_subscriber([cb = std::move(callback)](const std::shared_ptr<const void>& message) {
      cb(std::static_pointer_cast<const T>(message));
    });
  }

  // Every topic of this process's share of the graph, whatever its type, for components that
  // watch all traffic (the live view). Complete once every component is built: read it in
  // start(). Listening through Topic::add_subscriber declares no use of the topic.
  std::vector<Topic*> graph_topics() const { return bus_->topics(); }

  // Calls `callback` every `period` of graph time, first one period from now.
  TimerQueue::Id timer(Duration period, std::function<void()> callback);
  void cancel_timer(TimerQueue::Id id) { bus_->executor().cancel_timer(id); }

  const Clock& clock() const { return bus_->executor().clock(); }
  Time now() const { return clock().now(); }
  const Logger& logger() const { return logger_; }

  // Derived from the graph seed and the component's name: two components never share a stream,
  // and the same graph file always gives the same streams.
  std::uint64_t seed() const { return seed_; }
  std::mt19937_64 make_rng(std::string_view stream = {}) const;

  // The front end's service of type T (services.hpp), or nullptr.
  template <class T>
  std::shared_ptr<T> service() const {
    return config_.services.find<T>();
  }
  // Ends the run (for example when the robot reaches the end of the field).
  void shutdown(int exit_code) { bus_->executor().request_stop(exit_code); }

 private:
  std::string topic_of(std::string_view port) const;

  Config config_;
  mutable std::set<std::string> used_ports_;
  Bus* bus_;
  Logger logger_;
  std::uint64_t seed_;
};

std::uint64_t mix_seed(std::uint64_t seed, std::string_view label);

}  // namespace engrais::composition
