#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engrais/composition/executor.hpp"
#include "engrais/composition/type_support.hpp"

namespace engrais::composition {

using MessageCallback = std::function<void(const std::shared_ptr<const void>&)>;

enum class Endpoint { kPublisher, kSubscriber };

struct TopicUse {
  std::string component;
  Endpoint role;
};

// One named topic of the in-process bus. A message is published once as a shared immutable object;
// each local subscriber gets the same pointer through the executor's queue (no copy, no
// serialisation), and each remote sink (a Fast DDS writer) is handed it synchronously.
class Topic {
 public:
  Topic(std::string name, Executor& executor) : name_(std::move(name)), executor_(&executor) {}

  const std::string& name() const { return name_; }
  const TypeSupport* type() const { return type_; }
  const std::string& type_name() const { return type_name_; }
  const std::vector<TopicUse>& uses() const { return uses_; }
  bool has_local_subscribers() const { return !subscribers_.empty(); }

  void publish(const std::shared_ptr<const void>& message) const;
  // Delivers a message that arrived from another process to the local subscribers only.
  void deliver_local(const std::shared_ptr<const void>& message) const;

  void add_subscriber(MessageCallback callback);
  void add_remote_sink(MessageCallback sink) { remote_sinks_.push_back(std::move(sink)); }

 private:
  friend class Bus;
  std::string name_;
  Executor* executor_;
  const TypeSupport* type_ = nullptr;
  std::string type_name_;
  std::string type_origin_;  // who fixed the type, for error messages
  std::vector<TopicUse> uses_;
  // unique_ptr: deliveries point at the callbacks, which must not move when more are added.
  std::vector<std::unique_ptr<MessageCallback>> subscribers_;
  std::vector<MessageCallback> remote_sinks_;
};

class Bus {
 public:
  explicit Bus(Executor& executor) : executor_(&executor) {}
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  // Fixes a topic's type from the graph file's topics section before any component runs.
  void expect_type(std::string_view topic, std::string_view type_name, std::string_view origin);
  // Registers a component's use of a topic; a type that differs from an earlier use or from the
  // graph file is a GraphError naming both sides.
  Topic& declare(std::string_view topic, const TypeSupport& type, std::string_view component,
                 Endpoint role, std::string_view origin);

  Topic* find(std::string_view topic);
  std::vector<Topic*> topics();
  Executor& executor() { return *executor_; }

 private:
  Topic& get_or_create(std::string_view topic);
  Executor* executor_;
  std::map<std::string, std::unique_ptr<Topic>, std::less<>> topics_;
};

}  // namespace engrais::composition
