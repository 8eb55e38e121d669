#include "engrais/composition/host.hpp"

#include "engrais/composition/dds_bridge.hpp"
#include "engrais/composition/error.hpp"

namespace engrais::composition {

namespace {

bool on_host(const ComponentSpec& c, const std::string& host) {
  return host.empty() || c.host == host;
}

std::unique_ptr<Context> make_context(const GraphSpec& graph, const ComponentSpec& spec, Bus& bus,
                                      std::shared_ptr<LogSink> sink, Services services = {}) {
  Context::Config config;
  config.name = spec.name;
  config.type = spec.type;
  config.origin = spec.origin;
  // A component without a parameters block has no position of its own in the file; its
  // messages then point at the component ("file:line:col" of its name) instead.
  const bool placed = spec.parameters && !spec.parameters.Mark().is_null();
  const std::string& file = spec.parameters_file.empty() ? graph.file : spec.parameters_file;
  config.parameters = Parameters(spec.parameters, placed ? file : spec.origin,
                                 "component '" + spec.name + "'", spec.parameter_files);
  config.topic_namespace = spec.topic_namespace;
  config.remaps = spec.remaps;
  config.remap_origins = spec.remap_origins;
  config.graph_seed = graph.seed;
  config.log_sink = std::move(sink);
  config.services = std::move(services);
  return std::make_unique<Context>(std::move(config), bus);
}

// Builds one component and checks that it read every parameter and used every remapped port. A
// range or conversion error that a component did not locate itself (a duration out of range, a
// timer period that is not positive) is given the component's place in the graph file.
std::unique_ptr<Component> create_checked(const ComponentSpec& spec, Context& context) {
  std::unique_ptr<Component> component;
  try {
    component = Registry::global().create(spec.type, context, spec.origin);
  } catch (const GraphError&) {
    throw;
  } catch (const std::logic_error& e) {  // std::invalid_argument, std::out_of_range, ...
    const std::string what = e.what();
    if (what.rfind(spec.origin, 0) == 0) throw GraphError(what);
    throw GraphError(spec.origin + ": component '" + spec.name + "': " + what);
  }
  context.parameters().check_all_used();
  context.check_all_remaps_used();
  return component;
}

void expect_declared_types(const GraphSpec& graph, Bus& bus) {
  for (const auto& [name, topic] : graph.topics) {
    if (!topic.type.empty()) bus.expect_type(name, topic.type, topic.origin + " (topics section)");
  }
}

}  // namespace

Host::Host(GraphSpec graph, HostOptions options)
    : graph_(std::move(graph)), options_(std::move(options)) {
  sink_ = options_.log_sink ? options_.log_sink : std::make_shared<StderrSink>();
  if (!options_.host.empty()) {
    const bool known =
        std::find(graph_.hosts.begin(), graph_.hosts.end(), options_.host) != graph_.hosts.end();
    if (!known) {
      std::string hosts;
      for (const auto& h : graph_.hosts) hosts += (hosts.empty() ? "" : ", ") + h;
      throw GraphError(graph_.file + ": --host '" + options_.host +
                       "' is not a host of this graph (hosts: " +
                       (hosts.empty() ? std::string("none declared") : hosts) + ")");
    }
  }
  // Virtual time cannot be shared between processes, so a split graph runs on the steady clock.
  clock_kind_ = options_.clock.value_or(options_.host.empty() ? graph_.clock : ClockKind::kSteady);
  if (clock_kind_ == ClockKind::kVirtual && !options_.host.empty()) {
    throw GraphError(
        graph_.file +
        ": the virtual clock cannot cross processes; run a split graph on the steady clock");
  }
  if (clock_kind_ == ClockKind::kVirtual) {
    executor_ = std::make_unique<VirtualExecutor>();
  } else {
    executor_ = std::make_unique<RealTimeExecutor>();
  }
  bus_ = std::make_unique<Bus>(*executor_);
  logger_ = std::make_unique<Logger>("host" + (options_.host.empty() ? "" : ":" + options_.host),
                                     &executor_->clock(), sink_);

  std::map<std::string, TopicHosts> usage;
  if (!options_.host.empty()) usage = survey_all_hosts();
  build_local();
  if (!options_.host.empty()) wire_dds(usage);

  for (Topic* t : bus_->topics()) {
    bool has_pub = false, has_sub = false;
    for (const auto& u : t->uses()) (u.role == Endpoint::kPublisher ? has_pub : has_sub) = true;
    const auto spec = graph_.topics.find(t->name());
    const bool external = spec != graph_.topics.end() && spec->second.external;
    if (options_.host.empty() && has_sub && !has_pub && !external) {
      warn("topic '" + t->name() + "' has subscribers but no publisher");
    }
  }
}

Host::~Host() {
  // Components may reference the bus in their destructors; the DDS bridge posts into the executor.
  dds_.reset();
  components_.clear();
  contexts_.clear();
}

void Host::warn(const std::string& text) {
  warnings_.push_back(text);
  logger_->warn(text);
}

GraphCheck check_graph(const GraphSpec& graph, bool require_hosts) {
  // Build every component of every host once, on a throw-away bus, to learn which topics each one
  // publishes and subscribes (a constructor declares its topics and touches no hardware). This also
  // validates the whole graph on every board.
  VirtualExecutor scratch_executor;
  Bus scratch(scratch_executor);
  expect_declared_types(graph, scratch);
  std::map<std::string, std::string> host_of;
  GraphCheck check;
  auto quiet = std::make_shared<MemorySink>();
  for (const auto& spec : graph.components) {
    if (require_hosts && spec.host.empty()) {
      throw GraphError(spec.origin + ": component '" + spec.name +
                       "' has no host, but the graph is run split with --host");
    }
    host_of[spec.name] = spec.host;
    auto context = make_context(graph, spec, scratch, quiet);
    auto component = create_checked(spec, *context);
    check.port_topics[spec.name] = context->port_topics();
  }
  for (Topic* t : scratch.topics()) {
    auto& u = check.usage[t->name()];
    for (const auto& use : t->uses()) {
      (use.role == Endpoint::kPublisher ? u.publisher_hosts : u.subscriber_hosts)
          .insert(host_of[use.component]);
    }
    const auto spec = graph.topics.find(t->name());
    const bool external = spec != graph.topics.end() && spec->second.external;
    if (!u.subscriber_hosts.empty() && u.publisher_hosts.empty() && !external) {
      check.warnings.push_back("topic '" + t->name() + "' has subscribers but no publisher" +
                               (require_hosts ? std::string(" on any host") : std::string()));
    }
  }
  return check;
}

std::map<std::string, TopicHosts> Host::survey_all_hosts() {
  GraphCheck check = check_graph(graph_, true);
  for (const auto& w : check.warnings) warn(w);
  return check.usage;
}

void Host::build_local() {
  expect_declared_types(graph_, *bus_);
  for (const auto& spec : graph_.components) {
    if (!on_host(spec, options_.host)) continue;
    auto context = make_context(graph_, spec, *bus_, sink_, options_.services);
    auto component = create_checked(spec, *context);
    components_.emplace_back(spec.name, std::move(component));
    contexts_.push_back(std::move(context));
  }
  if (components_.empty()) {
    warn("no component runs on " +
         (options_.host.empty() ? std::string("this graph") : "host '" + options_.host + "'"));
  }
}

void Host::wire_dds(const std::map<std::string, TopicHosts>& usage) {
  const std::string& me = options_.host;
  std::vector<std::pair<Topic*, bool>> crossing;  // (topic, export?)
  for (const auto& [name, u] : usage) {
    Topic* topic = bus_->find(name);
    if (!topic) continue;
    auto others = [&](const std::set<std::string>& hosts) {
      return std::any_of(hosts.begin(), hosts.end(), [&](const std::string& h) { return h != me; });
    };
    const auto spec = graph_.topics.find(name);
    const bool observed = spec != graph_.topics.end() && spec->second.observe;
    if (u.publisher_hosts.count(me) && (observed || others(u.subscriber_hosts)))
      crossing.emplace_back(topic, true);
    // A topic no host of the graph publishes can only come from outside it (an operator's
    // tool): it is read from DDS too.
    if (u.subscriber_hosts.count(me) && (others(u.publisher_hosts) || u.publisher_hosts.empty()))
      crossing.emplace_back(topic, false);
  }
  if (crossing.empty()) return;
  DdsSettings settings;
  settings.domain_id = graph_.domain_id;
  settings.participant_name =
      "engrais/" + (graph_.name.empty() ? std::string("graph") : graph_.name) + "/" + me;
  settings.discovery_server =
      options_.discovery_server.empty() ? graph_.discovery_server : options_.discovery_server;
  settings.discovery_peers = graph_.discovery_peers;
  settings.loopback_only = graph_.loopback_only;
  // The variable turns security on for this host alone (a board's /etc/default/engrais).
  const char* security = std::getenv("ENGRAIS_DDS_SECURITY");
  settings.security_dir = security && *security ? std::string(security) : graph_.security_dir;
  settings.security_identity = me;
  if (!settings.security_dir.empty()) {
    security_files(settings.security_dir, me);
    // Fast DDS 2.9 cannot secure a discovery server (the server aborts when the RTPS messages
    // are encrypted, and its clients cannot match the secure discovery endpoints it relays), so
    // a secured host against one would only ever find nobody: refused before anything runs.
    const char* ros_server = std::getenv("ROS_DISCOVERY_SERVER");
    const std::string server = !settings.discovery_server.empty() ? settings.discovery_server
                               : ros_server                       ? std::string(ros_server)
                                                                  : std::string();
    if (!server.empty())
      throw GraphError("DDS-Security with the discovery server " + server +
                       ": Fast DDS 2.9 cannot secure a discovery server; remove the graph's "
                       "discovery_server (or --discovery-server, ROS_DISCOVERY_SERVER) and give "
                       "the hosts' addresses as graph.discovery_peers");
  }
  dds_ = std::make_unique<DdsBridge>(settings, sink_, executor_->clock());
  for (auto& [topic, is_export] : crossing) {
    const TopicQos qos = graph_.qos_of(topic->name());
    dds_endpoints_.push_back({topic->name(), is_export, qos.depth});
    if (is_export) {
      dds_->export_topic(*topic, qos);
    } else {
      dds_->import_topic(*topic, qos);
    }
  }
}

std::vector<std::string> Host::local_components() const {
  std::vector<std::string> names;
  for (const auto& [name, c] : components_) names.push_back(name);
  return names;
}

Component* Host::find_component(std::string_view name) const {
  for (const auto& [n, c] : components_) {
    if (n == name) return c.get();
  }
  return nullptr;
}

std::string Host::queue_report() const {
  const QueueStats q = executor_->queue_stats();
  std::string out = "deliveries queued " + std::to_string(q.deliveries) + " (peak " +
                    std::to_string(q.deliveries_peak) + ", " + std::to_string(q.delivery_slots) +
                    " slots), timers " + std::to_string(q.timers_scheduled) + " scheduled (" +
                    std::to_string(q.timers_created) + " created); DDS ";
  if (dds_endpoints_.empty()) return out + "none (every topic in this process)";
  std::string list;
  for (const DdsEndpoint& e : dds_endpoints_) {
    list += (list.empty() ? "" : ", ") + std::string(e.writer ? "writer " : "reader ") + e.topic +
            " depth " + std::to_string(e.depth);
  }
  return out + std::to_string(dds_endpoints_.size()) + " endpoints, KEEP_LAST: " + list;
}

void Host::request_stop(int exit_code) {
  executor_->request_stop(exit_code);
}

int Host::run() {
  std::size_t started = 0;
  int code = 0;
  try {
    for (auto& [name, component] : components_) {
      component->start();
      ++started;
    }
    const Time end = options_.duration.has_value() || graph_.duration.has_value()
                         ? executor_->clock().now() +
                               options_.duration.value_or(graph_.duration.value_or(Duration{0}))
                         : Time::max();
    if (auto* v = dynamic_cast<VirtualExecutor*>(executor_.get())) {
      v->run_until(end);
    } else {
      static_cast<RealTimeExecutor*>(executor_.get())->run_until(end);
    }
    code = executor_->exit_code();
  } catch (...) {
    for (std::size_t i = started; i-- > 0;) components_[i].second->stop();
    throw;
  }
  for (std::size_t i = started; i-- > 0;) components_[i].second->stop();
  return code;
}

}  // namespace engrais::composition
