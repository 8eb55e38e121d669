// End-to-end: the engrais-host binary runs the demo graph in one process, then split across two
// processes over Fast DDS on this machine (simple discovery, then a discovery server the test
// starts itself, named on the command line or through ROS_DISCOVERY_SERVER). Every child process
// is owned by a guard that kills it when the test ends, passes or fails, and every wait is bounded.
// Every participant is restricted to loopback (ENGRAIS_DDS_LOOPBACK=1); every child also gets
// ENGRAIS_DDS_REQUIRE_LOOPBACK=1, so a host started without the restriction fails, and each split
// run checks that the peers it discovered announced loopback locators only.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using std::chrono::seconds;

std::string read_file(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A child process with stdout and stderr in one log file. The destructor kills and reaps it.
class Child {
 public:
  Child(std::vector<std::string> argv, fs::path log, std::vector<std::string> extra_env = {})
      : argv_(std::move(argv)), log_(std::move(log)) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    std::vector<char*> args;
    for (auto& a : argv_) args.push_back(a.data());
    args.push_back(nullptr);
    std::vector<std::string> env_strings;
    for (char** e = environ; *e; ++e) {
      const std::string entry(*e);
      // The test decides on discovery and transports; the caller's shell must not leak in.
      if (entry.rfind("ROS_DISCOVERY_SERVER=", 0) == 0 || entry.rfind("ENGRAIS_DDS_", 0) == 0)
        continue;
      env_strings.push_back(entry);
    }
    // The suite's guard: a host whose participant is not restricted to loopback refuses to start.
    env_strings.push_back("ENGRAIS_DDS_REQUIRE_LOOPBACK=1");
    for (auto& e : extra_env) env_strings.push_back(e);
    std::vector<char*> env;
    for (auto& e : env_strings) env.push_back(e.data());
    env.push_back(nullptr);
    const int rc = posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), env.data());
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) {
      pid_ = -1;
      ADD_FAILURE() << "cannot start " << argv_[0] << ": " << std::strerror(rc);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() {
    if (running()) {
      ::kill(pid_, SIGKILL);
      wait_for(seconds(5));
    }
  }

  bool running() const { return pid_ > 0 && !status_; }

  // The raw wait status once the child has ended within `timeout`, else nothing.
  std::optional<int> wait_for(Clock::duration timeout) {
    const auto deadline = Clock::now() + timeout;
    while (running()) {
      int status = 0;
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        status_ = status;
        break;
      }
      if (r < 0 || Clock::now() >= deadline) break;
      std::this_thread::sleep_for(milliseconds(10));
    }
    return status_;
  }

  void signal(int sig) const {
    if (running()) ::kill(pid_, sig);
  }
  std::string log() const { return read_file(log_); }
  pid_t pid() const { return pid_; }

 private:
  std::vector<std::string> argv_;
  fs::path log_;
  pid_t pid_ = -1;
  std::optional<int> status_;
};

std::string describe(const std::optional<int>& status) {
  if (!status) return "still running";
  if (WIFEXITED(*status)) return "exit " + std::to_string(WEXITSTATUS(*status));
  if (WIFSIGNALED(*status)) return "killed by signal " + std::to_string(WTERMSIG(*status));
  return "status " + std::to_string(*status);
}

bool exited_with(const std::optional<int>& status, int code) {
  return status && WIFEXITED(*status) && WEXITSTATUS(*status) == code;
}

// A scratch folder per test, removed at the end.
class TempDir {
 public:
  explicit TempDir(const std::string& name) {
    path_ = fs::temp_directory_path() / ("engrais_it_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    if (!::testing::Test::HasFailure()) fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// A DDS domain of its own for each test, held until the test ends, so that concurrent tests (and
// concurrent ctest runs of several presets) never share one: the domain is taken by an exclusive
// lock on a file named after it, which the kernel drops when the holder dies. Fast DDS's port
// formula allows domains up to 232.
class DomainLease {
 public:
  DomainLease() {
    constexpr int kFirst = 20, kCount = 213;
    const int start = static_cast<int>(static_cast<unsigned>(::getpid()) % kCount);
    for (int i = 0; i < kCount && domain_ < 0; ++i) {
      const int domain = kFirst + (start + i) % kCount;
      const fs::path lock =
          fs::temp_directory_path() / ("engrais_dds_domain_" + std::to_string(domain) + ".lock");
      const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
      if (fd < 0) continue;
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
        fd_ = fd;
        domain_ = domain;
      } else {
        ::close(fd);
      }
    }
    if (domain_ < 0)
      ADD_FAILURE() << "no free DDS domain in " << kFirst << ".." << kFirst + kCount - 1;
  }
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;
  ~DomainLease() {
    if (fd_ >= 0) ::close(fd_);
  }
  int domain() const { return domain_; }

 private:
  int fd_ = -1;
  int domain_ = -1;
};

// A copy of the demo graph on its own domain.
fs::path demo_graph_on_domain(const TempDir& dir, int domain) {
  std::string text = read_file(ENGRAIS_DEMO_GRAPH);
  const std::string anchor = "graph:\n";
  const auto at = text.find(anchor);
  if (at == std::string::npos) {
    ADD_FAILURE() << "demo graph has no 'graph:' section";
    return {};
  }
  text.insert(at + anchor.size(), "  domain_id: " + std::to_string(domain) + "\n");
  const fs::path path = dir.path() / "demo.yaml";
  std::ofstream(path) << text;
  return path;
}

int free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof addr;
  int port = 0;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0) {
    port = ntohs(addr.sin_port);
  }
  ::close(fd);
  return port;
}

bool wait_for_log(const Child& child, const std::string& needle, Clock::duration timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (child.log().find(needle) != std::string::npos) return true;
    std::this_thread::sleep_for(milliseconds(20));
  }
  return false;
}

TEST(EngraisHostIntegration, DemoGraphInOneProcess) {
  TempDir dir("single");
  Child host({ENGRAIS_HOST_BIN, "--graph", ENGRAIS_DEMO_GRAPH}, dir.path() / "host.log");
  const auto status = host.wait_for(seconds(20));
  EXPECT_TRUE(exited_with(status, 0)) << describe(status) << "\n" << host.log();
  EXPECT_NE(host.log().find("OK: received 200 of 200"), std::string::npos) << host.log();
}

TEST(EngraisHostIntegration, HostNotInTheGraphExitsWithCode2) {
  TempDir dir("badhost");
  Child host({ENGRAIS_HOST_BIN, "--graph", ENGRAIS_DEMO_GRAPH, "--host", "tractor"},
             dir.path() / "host.log");
  const auto status = host.wait_for(seconds(20));
  EXPECT_TRUE(exited_with(status, 2)) << describe(status) << "\n" << host.log();
  EXPECT_NE(host.log().find("--host 'tractor' is not a host of this graph (hosts: source, sink)"),
            std::string::npos)
      << host.log();
}

// engrais-host running `host` of `graph`, then `extra_args`.
std::vector<std::string> host_args(const fs::path& graph, const std::string& host,
                                   const std::vector<std::string>& extra_args = {}) {
  std::vector<std::string> a{ENGRAIS_HOST_BIN, "--graph", graph.string(), "--host", host};
  a.insert(a.end(), extra_args.begin(), extra_args.end());
  return a;
}

constexpr const char* kLoopbackOnly = "ENGRAIS_DDS_LOOPBACK=1";

// The locators after "; LABEL locators: " on each "discovered participant" line of `log` whose
// name starts with `participant` ("" matches all), one list per line.
std::vector<std::vector<std::string>> announced_locators(const std::string& log,
                                                         const std::string& participant,
                                                         const std::string& label) {
  std::vector<std::vector<std::string>> out;
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("discovered participant '" + participant) == std::string::npos) continue;
    const std::string key = "; " + label + " locators: ";
    const auto at = line.find(key);
    if (at == std::string::npos) continue;
    const auto from = at + key.size();
    std::istringstream words(line.substr(from, line.find(';', from) - from));
    std::vector<std::string> list;
    for (std::string w; words >> w;) list.push_back(w);
    out.push_back(list);
  }
  return out;
}

// Every locator that the participants named `peer` ("" for all) announced is a UDPv4 one on
// 127.0.0.1; with `must_announce`, one was discovered and announced both kinds. (A discovery
// server, listening on the -l address only, announces no data locator.)
void expect_on_loopback(const std::string& log, const std::string& peer, bool must_announce) {
  for (const char* label : {"metatraffic", "data"}) {
    const auto lists = announced_locators(log, peer, label);
    if (must_announce) {
      ASSERT_FALSE(lists.empty()) << "no discovery of '" << peer << "':\n" << log;
    }
    for (const auto& list : lists) {
      if (must_announce) {
        EXPECT_FALSE(list.empty()) << peer << " announced no " << label << " locator:\n" << log;
      }
      for (const auto& locator : list)
        EXPECT_EQ(locator.rfind("UDPv4:[127.0.0.1]:", 0), 0U)
            << "a participant announced " << label << " locator " << locator << ":\n"
            << log;
    }
  }
}

// The demo graph split over two engrais-host processes: the sink first, so that it is discovering
// when the source starts; the checker exits 0 only when all 200 counts arrived in order. The source
// keeps running after its last message and must stop cleanly on SIGINT.
void run_split(const std::string& name, int domain, const std::vector<std::string>& extra_args,
               std::vector<std::string> extra_env, std::string* sink_log = nullptr) {
  extra_env.push_back(kLoopbackOnly);
  TempDir dir(name);
  const fs::path graph = demo_graph_on_domain(dir, domain);
  ASSERT_FALSE(graph.empty());
  Child sink(host_args(graph, "sink", extra_args), dir.path() / "sink.log", extra_env);
  Child source(host_args(graph, "source", extra_args), dir.path() / "source.log", extra_env);
  const auto sink_status = sink.wait_for(seconds(30));
  EXPECT_TRUE(exited_with(sink_status, 0))
      << "sink: " << describe(sink_status) << "\n--- sink log:\n"
      << sink.log() << "--- source log:\n"
      << source.log();
  EXPECT_NE(sink.log().find("OK: received 200 of 200 messages in order"), std::string::npos)
      << sink.log();
  EXPECT_NE(source.log().find("sent 200 messages"), std::string::npos) << source.log();
  expect_on_loopback(sink.log(), "engrais/demo/source", true);
  expect_on_loopback(source.log(), "engrais/demo/sink", true);
  expect_on_loopback(sink.log(), "", false);  // a discovery server too
  if (sink_log) *sink_log = sink.log();
  ASSERT_TRUE(source.running()) << "source ended before SIGINT: " << source.log();
  source.signal(SIGINT);
  const auto source_status = source.wait_for(seconds(10));
  EXPECT_TRUE(exited_with(source_status, 0))
      << "source after SIGINT: " << describe(source_status) << "\n"
      << source.log();
}

TEST(EngraisHostIntegration, SplitOverFastDdsSimpleDiscovery) {
  DomainLease domain;
  ASSERT_GE(domain.domain(), 0);
  run_split("simple", domain.domain(), {}, {});
}

// The guard itself: a child without ENGRAIS_DDS_LOOPBACK, whose participant would use the default
// transports (multicast on every interface), refuses to start and names the restriction.
TEST(EngraisHostIntegration, UnrestrictedParticipantIsRefusedWhenLoopbackIsRequired) {
  DomainLease domain;
  ASSERT_GE(domain.domain(), 0);
  TempDir dir("unrestricted");
  const fs::path graph = demo_graph_on_domain(dir, domain.domain());
  ASSERT_FALSE(graph.empty());
  Child sink(host_args(graph, "sink"), dir.path() / "sink.log");
  const auto status = sink.wait_for(seconds(20));
  EXPECT_TRUE(exited_with(status, 2)) << describe(status) << "\n" << sink.log();
  EXPECT_NE(sink.log().find("'engrais/demo/sink' is not restricted to loopback"), std::string::npos)
      << sink.log();
}

// fast-discovery-server on a free loopback port; stopped (and reaped) by its guard.
class DiscoveryServer {
 public:
  explicit DiscoveryServer(const TempDir& dir)
      : port_(free_udp_port()),
        process_({ENGRAIS_DISCOVERY_SERVER_BIN, "-i", "0", "-l", "127.0.0.1", "-p",
                  std::to_string(port_)},
                 dir.path() / "server.log") {}
  ~DiscoveryServer() {
    process_.signal(SIGINT);
    if (!process_.wait_for(seconds(3))) process_.signal(SIGKILL);
  }
  bool wait_ready() { return wait_for_log(process_, "Server is running", seconds(10)); }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  std::string log() const { return process_.log(); }
  int port() const { return port_; }

 private:
  int port_;
  Child process_;
};

TEST(EngraisHostIntegration, SplitOverFastDdsDiscoveryServerFlag) {
  if (std::string(ENGRAIS_DISCOVERY_SERVER_BIN).find("NOTFOUND") != std::string::npos)
    GTEST_SKIP() << "fast-discovery-server not installed";
  TempDir dir("ds_flag");
  DiscoveryServer server(dir);
  ASSERT_GT(server.port(), 0);
  ASSERT_TRUE(server.wait_ready()) << server.log();
  std::string sink_log;
  DomainLease domain;
  ASSERT_GE(domain.domain(), 0);
  run_split("ds_flag_hosts", domain.domain(), {"--discovery-server", server.address()}, {},
            &sink_log);
  EXPECT_NE(sink_log.find("discovery through server " + server.address()), std::string::npos)
      << sink_log;
}

TEST(EngraisHostIntegration, SplitOverFastDdsDiscoveryServerEnv) {
  if (std::string(ENGRAIS_DISCOVERY_SERVER_BIN).find("NOTFOUND") != std::string::npos)
    GTEST_SKIP() << "fast-discovery-server not installed";
  TempDir dir("ds_env");
  DiscoveryServer server(dir);
  ASSERT_GT(server.port(), 0);
  ASSERT_TRUE(server.wait_ready()) << server.log();
  DomainLease domain;
  ASSERT_GE(domain.domain(), 0);
  run_split("ds_env_hosts", domain.domain(), {}, {"ROS_DISCOVERY_SERVER=" + server.address()});
}

// Negative controls for the two discovery-server routes: pointed at a loopback port where no
// server listens, the hosts must not find each other, although simple discovery (which the
// loopback initial peers would carry) delivers within a second when the setting is ignored.
void expect_no_discovery(const std::string& name, const std::vector<std::string>& extra_args,
                         const std::vector<std::string>& extra_env) {
  DomainLease domain;
  ASSERT_GE(domain.domain(), 0);
  TempDir dir(name);
  const fs::path graph = demo_graph_on_domain(dir, domain.domain());
  ASSERT_FALSE(graph.empty());
  std::vector<std::string> env = extra_env;
  env.push_back(kLoopbackOnly);
  Child sink(host_args(graph, "sink", extra_args), dir.path() / "sink.log", env);
  Child source(host_args(graph, "source", extra_args), dir.path() / "source.log", env);
  std::this_thread::sleep_for(seconds(6));
  EXPECT_TRUE(sink.running()) << "sink: " << describe(sink.wait_for(seconds(0))) << "\n"
                              << sink.log();
  EXPECT_EQ(sink.log().find("discovered participant"), std::string::npos) << sink.log();
  EXPECT_EQ(source.log().find("discovered participant"), std::string::npos) << source.log();
  EXPECT_EQ(sink.log().find("OK: received"), std::string::npos) << sink.log();
}

TEST(EngraisHostIntegration, DiscoveryServerFlagWithoutServerFindsNoPeer) {
  const std::string nowhere = "127.0.0.1:" + std::to_string(free_udp_port());
  expect_no_discovery("ds_flag_none", {"--discovery-server", nowhere}, {});
}

TEST(EngraisHostIntegration, DiscoveryServerEnvWithoutServerFindsNoPeer) {
  const std::string nowhere = "127.0.0.1:" + std::to_string(free_udp_port());
  expect_no_discovery("ds_env_none", {}, {"ROS_DISCOVERY_SERVER=" + nowhere});
}

}  // namespace
