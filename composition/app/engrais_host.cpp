// engrais-host: runs a component graph, whole or one host's share of it.
#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdlib>
#include <iostream>

#include "engrais/composition/error.hpp"
#include "engrais/composition/graph.hpp"
#include "engrais/composition/host.hpp"

namespace {

engrais::composition::Host* g_host = nullptr;

void on_signal(int) {
  if (g_host) g_host->request_stop(0);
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
  bool verbose = false;
  app.add_option("-g,--graph", graph_path, "graph file (YAML)");
  app.add_option("--host", host_name, "run only the components of this host");
  app.add_option("--clock", clock_name, "override the clock: virtual or steady")
      ->check(CLI::IsMember({"virtual", "steady"}));
  app.add_option("--duration", duration, "stop after this many seconds of graph time")
      ->check(CLI::PositiveNumber);
  app.add_option("--discovery-server", discovery, "IP:PORT of a Fast DDS discovery server");
  app.add_flag("--list-components", list, "list the registered component types and exit");
  app.add_flag("-v,--verbose", verbose, "log debug messages");
  CLI11_PARSE(app, argc, argv);

  if (list) {
    for (const auto& [type, summary] : Registry::global().list())
      std::cout << type << "\n    " << summary << "\n";
    return 0;
  }
  if (graph_path.empty()) {
    std::cerr << "engrais-host: --graph is required (see --help)\n";
    return 2;
  }
  try {
    HostOptions options;
    options.host = host_name;
    if (!clock_name.empty())
      options.clock = clock_name == "virtual" ? ClockKind::kVirtual : ClockKind::kSteady;
    if (duration > 0) options.duration = from_seconds(duration);
    options.discovery_server = discovery;
    options.log_sink = std::make_shared<StderrSink>(verbose ? LogLevel::kDebug : LogLevel::kInfo);
    Host host(load_graph(graph_path), options);
    g_host = &host;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    const int code = host.run();
    g_host = nullptr;
    return code;
  } catch (const GraphError& e) {
    std::cerr << "engrais-host: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "engrais-host: error: " << e.what() << "\n";
    return 1;
  }
}
