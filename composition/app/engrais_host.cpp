#include <algorithm>
// engrais-host: runs a component graph, whole or one host's share of it.
#include <CLI/CLI.hpp>

#include <pthread.h>

#include <csignal>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <thread>

#include "engrais/composition/data_path.hpp"
#include "engrais/composition/error.hpp"
#include "engrais/composition/exit_code.hpp"
#include "engrais/composition/graph.hpp"
#include "engrais/composition/host.hpp"
#include "engrais/recording/mcap_error.hpp"
#include "engrais/recording/record_replay.hpp"

namespace {

// SIGINT and SIGTERM are blocked in every thread (Fast DDS starts its threads inside the Host
// constructor and inherits the mask) and taken by this thread with sigwait, so the host is stopped
// from ordinary code: waking the executor's condition variable is not async-signal-safe, and a
// signal handler doing it could deadlock. A second signal ends the process at once.
class StopSignals {
 public:
  StopSignals() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    sigaddset(&set_, SIGUSR1);  // only from the destructor: ends the waiter
    pthread_sigmask(SIG_BLOCK, &set_, nullptr);
    waiter_ = std::thread([this] { wait(); });
  }
  ~StopSignals() {
    attach(nullptr);
    pthread_kill(waiter_.native_handle(), SIGUSR1);
    waiter_.join();
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // A stop that arrived while the host was being built is passed on as soon as it exists.
  void attach(engrais::composition::Host* host) {
    std::lock_guard lock(mutex_);
    host_ = host;
    if (host_ && requested_) host_->request_stop(0);
  }

 private:
  void wait() {
    for (;;) {
      int sig = 0;
      if (sigwait(&set_, &sig) != 0 || sig == SIGUSR1) return;
      std::lock_guard lock(mutex_);
      if (requested_) std::_Exit(128 + sig);
      requested_ = true;
      if (host_) host_->request_stop(0);
    }
  }

  sigset_t set_;
  std::mutex mutex_;
  engrais::composition::Host* host_ = nullptr;
  bool requested_ = false;
  std::thread waiter_;
};

// --status: an engrais::StatusMonitor on /diagnostics. A graph split over hosts gets it on a host
// of its own, which this process then runs unless --host names another (the other hosts carry
// /diagnostics over Fast DDS only when their graph file has the monitor too).
void add_status_monitor(engrais::composition::GraphSpec& graph, std::string& host_name) {
  using namespace engrais::composition;
  // A graph that has its own monitor (launch_cfg/robot.yaml: host monitor) is run as that host:
  // every host of the graph then knows that /diagnostics leaves it.
  for (const auto& c : graph.components) {
    if (c.type != "engrais::StatusMonitor") continue;
    if (host_name.empty()) host_name = c.host;
    return;
  }
  if (!graph.topics.count("/diagnostics")) {
    TopicSpec topic;
    topic.name = "/diagnostics";
    topic.type = "diagnostic_msgs/msg/DiagnosticArray";
    topic.origin = "--status";
    graph.topics[topic.name] = topic;
  }
  ComponentSpec monitor;
  monitor.name = "status";
  monitor.type = "engrais::StatusMonitor";
  monitor.remaps = {{"diagnostics", "/diagnostics"}};
  monitor.origin = "--status";
  if (!graph.hosts.empty()) {
    monitor.host = "status";
    if (std::find(graph.hosts.begin(), graph.hosts.end(), "status") == graph.hosts.end())
      graph.hosts.push_back("status");
    if (host_name.empty()) host_name = "status";
  }
  graph.components.push_back(monitor);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace engrais::composition;
  CLI::App app{
      "engrais-host: runs an Engrais component graph.\n"
      "Without --host the whole graph runs in this process (on the graph's clock); with --host "
      "NAME\n"
      "only the components assigned to NAME run, on the steady clock, and the topics that cross\n"
      "hosts are carried over Fast DDS (simple discovery, the graph's discovery_server, or the\n"
      "ROS_DISCOVERY_SERVER variable). Ctrl-C stops cleanly."};
  std::string graph_path;
  std::string host_name;
  std::string clock_name;
  std::string discovery;
  double duration = 0.0;
  bool list = false;
  bool data_dir = false;
  bool check = false;
  bool list_hosts = false;
  bool list_topics = false;
  bool verbose = false;
  bool status = false;
  app.add_option("-g,--graph", graph_path, "graph file (YAML)");
  app.add_option("--host", host_name, "run only the components of this host");
  app.add_option("--clock", clock_name, "override the clock: virtual or steady")
      ->check(CLI::IsMember({"virtual", "steady"}));
  app.add_option("--duration", duration, "stop after this many seconds of graph time")
      ->check(CLI::PositiveNumber);
  app.add_option("--discovery-server", discovery, "IP:PORT of a Fast DDS discovery server");
  app.add_flag("--list-components", list, "list the registered component types and exit");
  app.add_flag("--data-dir", data_dir,
               "print the folder the shipped launch_cfg/ is read from and exit (see "
               "ENGRAIS_DATA_DIR)");
  app.add_flag("--check", check,
               "build every component of every host without starting any, report mistakes "
               "and exit (0: valid)");
  app.add_flag("--list-hosts", list_hosts,
               "print the graph's hosts, one a line, and exit (for engrais-launch and scripts)");
  app.add_flag("--list-topics", list_topics,
               "print each host's topics as 'HOST publish|subscribe TOPIC', one a line, and exit "
               "(scripts/make-security.sh derives the DDS permissions from it)");
  app.add_flag("-v,--verbose", verbose, "log debug messages");
  app.add_flag("--status", status,
               "show the graph's health (its components' /diagnostics) as a table every second; "
               "for a graph split over hosts, without --host this runs only the table and "
               "listens to the others over Fast DDS");
  engrais::recording::RecordReplayOptions record_replay;
  app.add_option("--record", record_replay.record,
                 "record the graph's topics to this MCAP file (ROS 2 profile: ros2msg, cdr)");
  app.add_option("--replay", record_replay.replay,
                 "publish the topics of this MCAP recording into the graph at their recorded "
                 "times (the run ends 1 s after the last message unless the graph has a duration)");
  app.add_option("--topics", record_replay.topics,
                 "only these topics (space or comma separated) for --replay, else --record")
      ->delimiter(',');
  app.add_option("--rate", record_replay.rate,
                 "replay speed on the steady clock (--clock steady); the virtual clock replays "
                 "as fast as the CPU allows")
      ->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11's own codes (105 for a failed check, 106 for an extra argument, ...) would break the
    // promise of one exit code for bad input.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  if (list) {
    for (const auto& [type, summary] : Registry::global().list())
      std::cout << type << "\n    " << summary << "\n";
    return 0;
  }
  if (data_dir) {
    std::cout << engrais::composition::data_path("launch_cfg").parent_path().string() << "\n";
    return 0;
  }
  if (!record_replay.topics.empty() && record_replay.record.empty() &&
      record_replay.replay.empty()) {
    std::cerr << "engrais-host: --topics needs --record or --replay\n";
    return 2;
  }
  if (graph_path.empty()) {
    std::cerr << "engrais-host: --graph is required (see --help)\n";
    return 2;
  }
  return exit_code_of<engrais::recording::McapError, GraphError>("engrais-host", [&] {
    if (list_hosts) {
      for (const auto& h : load_graph(graph_path).hosts) std::cout << h << "\n";
      return 0;
    }
    if (list_topics) {
      const GraphSpec graph = load_graph(graph_path);
      const GraphCheck result = check_graph(graph, !graph.hosts.empty());
      for (const auto& [topic, hosts] : result.usage) {
        for (const auto& h : hosts.publisher_hosts) std::cout << h << " publish " << topic << "\n";
        for (const auto& h : hosts.subscriber_hosts)
          std::cout << h << " subscribe " << topic << "\n";
      }
      return 0;
    }
    if (check) {
      const GraphSpec graph = load_graph(graph_path);
      const GraphCheck result = check_graph(graph, !graph.hosts.empty());
      for (const auto& w : result.warnings) std::cerr << "engrais-host: warning: " << w << "\n";
      std::size_t crossing = 0;
      for (const auto& [topic, hosts] : result.usage) {
        std::set<std::string> all = hosts.publisher_hosts;
        all.insert(hosts.subscriber_hosts.begin(), hosts.subscriber_hosts.end());
        if (all.size() > 1) ++crossing;
      }
      std::cout << graph_path << ": OK, " << graph.components.size() << " components, "
                << result.usage.size() << " topics (" << crossing << " crossing hosts), "
                << graph.hosts.size() << " hosts\n";
      return 0;
    }
    HostOptions options;
    options.host = host_name;
    if (!clock_name.empty())
      options.clock = clock_name == "virtual" ? ClockKind::kVirtual : ClockKind::kSteady;
    if (duration > 0) {
      try {
        options.duration = from_seconds(duration);
      } catch (const std::out_of_range& e) {
        std::cerr << "engrais-host: --duration: " << e.what() << "\n";
        return 2;
      }
    }
    options.discovery_server = discovery;
    options.log_sink = std::make_shared<StderrSink>(verbose ? LogLevel::kDebug : LogLevel::kInfo);
    StopSignals stop_signals;
    GraphSpec graph = load_graph(graph_path);
    if (status) add_status_monitor(graph, host_name);
    options.host = host_name;
    const ClockKind clock =
        options.clock.value_or(host_name.empty() ? graph.clock : ClockKind::kSteady);
    Host host(std::move(graph), options);
    engrais::recording::RecordReplay recording(host, clock, record_replay, options.log_sink);
    stop_signals.attach(&host);
    // Detached before the host is destroyed, on every way out.
    struct Detach {
      StopSignals& signals;
      ~Detach() { signals.attach(nullptr); }
    } detach{stop_signals};
    const int code = host.run();
    recording.finish();
    return code;
  });
}
