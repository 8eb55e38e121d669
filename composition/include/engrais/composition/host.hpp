#pragma once

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "engrais/composition/bus.hpp"
#include "engrais/composition/component.hpp"
#include "engrais/composition/graph.hpp"
#include "engrais/composition/logger.hpp"
#include "engrais/composition/services.hpp"

namespace engrais::composition {

class DdsBridge;

// Which hosts publish and subscribe a topic.
struct TopicHosts {
  std::set<std::string> publisher_hosts;
  std::set<std::string> subscriber_hosts;
};

struct GraphCheck {
  std::map<std::string, TopicHosts> usage;
  // component -> port -> topic, every port that the component uses.
  std::map<std::string, std::map<std::string, std::string>> port_topics;
  std::vector<std::string> warnings;
};

// Builds every component of every host (without starting any) and checks its parameters and
// topic types; throws GraphError on the first mistake. `require_hosts`: every component must name
// its host, as a split graph needs.
GraphCheck check_graph(const GraphSpec& graph, bool require_hosts);

struct HostOptions {
  std::string host;                  // empty: the whole graph in this process
  std::optional<ClockKind> clock;    // default: the graph's; a split graph runs on the steady clock
  std::optional<Duration> duration;  // default: the graph's; none: until stopped
  std::string discovery_server;      // overrides the graph's
  std::shared_ptr<LogSink> log_sink;  // default: stderr
  Services services;                  // handed to every component of this process
};

// Builds the share of a graph that runs in this process, wires its topics (in-process, or over
// Fast DDS when the other side is on another host) and runs it.
class Host {
 public:
  Host(GraphSpec graph, HostOptions options);
  ~Host();
  Host(const Host&) = delete;
  Host& operator=(const Host&) = delete;

  // start() every component, run until the duration, a shutdown request or request_stop(), then
  // stop() them in reverse order. Returns the exit code asked for (0 when the duration ran out).
  int run();
  void request_stop(int exit_code);  // signal-handler safe

  Bus& bus() { return *bus_; }
  Executor& executor() { return *executor_; }
  const GraphSpec& graph() const { return graph_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  std::vector<std::string> local_components() const;
  // The component of that name running in this process, or nullptr; front ends such as
  // engrais-sim read a run's results from it once run() has returned.
  Component* find_component(std::string_view name) const;
  const DdsBridge* dds() const { return dds_.get(); }
  // One line on what the graph holds queued: the executor's deliveries (now, peak, slots) and
  // timers, and each DDS endpoint's history bound (KEEP_LAST depth), or that none exists. From
  // the executor's thread (a timer) or once run() has returned.
  std::string queue_report() const;

 private:
  std::map<std::string, TopicHosts> survey_all_hosts();
  void build_local();
  void wire_dds(const std::map<std::string, TopicHosts>& usage);
  void warn(const std::string& text);

  GraphSpec graph_;
  HostOptions options_;
  ClockKind clock_kind_;
  std::shared_ptr<LogSink> sink_;
  std::unique_ptr<Executor> executor_;
  std::unique_ptr<Bus> bus_;
  std::unique_ptr<Logger> logger_;
  std::vector<std::unique_ptr<Context>> contexts_;
  std::vector<std::pair<std::string, std::unique_ptr<Component>>> components_;
  std::unique_ptr<DdsBridge> dds_;
  struct DdsEndpoint {
    std::string topic;
    bool writer;
    int depth;
  };
  std::vector<DdsEndpoint> dds_endpoints_;
  std::vector<std::string> warnings_;
};

}  // namespace engrais::composition
