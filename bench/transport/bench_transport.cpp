// Transport latency of a 360-beam sensor_msgs/LaserScan:
//  - in one process, publish to subscriber callback through Context/Bus/Topic/VirtualExecutor, with
//    the heap allocations per publish counted by a replaced global operator new;
//  - across two processes over Fast DDS (default transports, so shared memory on one machine), a
//    ping-pong with a child process (this binary re-run with --pong-engrais or --pong-raw), once
//    through the Engrais path (Bus -> DdsBridge -> RealTimeExecutor callback on both sides) and
//    once with plain DataWriter/DataReader on the generated LaserScanPubSubType, measured side by
//    side in the same run. Counters: median and p99 of the round trip and of RTT/2, in
//    microseconds.
#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <thread>
#include <vector>

#include "engrais/composition/context.hpp"
#include "engrais/composition/dds_bridge.hpp"
#include "engrais/composition/dds_loopback.hpp"
#include "engrais/msgs/sensor_msgs.hpp"
#include "engrais/statistics/percentile.hpp"

// ---- allocation counting --------------------------------------------------------------------
// Per thread, so that Fast DDS threads of the two-process benchmarks never pollute the in-process
// count.
namespace {
thread_local std::size_t t_allocations = 0;
}

void* operator new(std::size_t size) {
  ++t_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  ++t_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace {

namespace ec = engrais::composition;
namespace dds = eprosima::fastdds::dds;
using sensor_msgs::msg::LaserScan;
using SteadyClock = std::chrono::steady_clock;

LaserScan make_scan() {
  LaserScan scan;
  scan.header().frame_id("lidar_front");
  scan.angle_min(-3.14159265f);
  scan.angle_max(3.14159265f);
  scan.angle_increment(2 * 3.14159265f / 360);
  scan.scan_time(1.0f / 15);
  scan.range_min(0.05f);
  scan.range_max(25.0f);
  std::vector<float> ranges(360), intensities(360);
  for (int i = 0; i < 360; ++i) {
    ranges[i] = 1.0f + 0.01f * i;
    intensities[i] = 100.0f + i;
  }
  scan.ranges(std::move(ranges));
  scan.intensities(std::move(intensities));
  return scan;
}

using engrais::statistics::percentile;

double p99(const std::vector<double>& v) {
  return percentile(v, 0.99);
}

ec::Context::Config config(const std::string& name) {
  ec::Context::Config c;
  c.name = name;
  c.type = "bench";
  c.origin = "bench_transport";
  return c;
}

// ---- in process ---------------------------------------------------------------------------------

// One scan object published again and again: the transport's own cost, which must allocate
// nothing once the delivery ring has grown.
void BM_InProcess_LaserScan_PublishToCallback(benchmark::State& state) {
  ec::VirtualExecutor executor;
  ec::Bus bus(executor);
  ec::Context driver(config("driver"), bus);
  ec::Context filter(config("filter"), bus);
  SteadyClock::time_point received;
  const LaserScan* seen = nullptr;
  filter.subscribe<LaserScan>("/front/scan", [&](const std::shared_ptr<const LaserScan>& scan) {
    received = SteadyClock::now();
    seen = scan.get();
  });
  const auto publisher = driver.publisher<LaserScan>("/front/scan");
  const auto scan = std::make_shared<const LaserScan>(make_scan());
  for (int i = 0; i < 1000; ++i) {  // warm-up: grow the delivery ring
    publisher.publish(scan);
    executor.drain();
  }
  std::vector<double> latency_ns;
  latency_ns.reserve(1 << 22);
  std::size_t allocations = 0;
  for (auto _ : state) {
    const std::size_t before = t_allocations;
    const auto sent = SteadyClock::now();
    publisher.publish(scan);
    executor.drain();
    allocations += t_allocations - before;
    if (latency_ns.size() < latency_ns.capacity())
      latency_ns.push_back(std::chrono::duration<double, std::nano>(received - sent).count());
    benchmark::DoNotOptimize(seen);
  }
  if (seen != scan.get()) state.SkipWithError("subscriber got a different pointer");
  state.counters["p50_ns"] = percentile(latency_ns, 0.5);
  state.counters["p99_ns"] = p99(latency_ns);
  state.counters["allocs_per_publish"] =
      static_cast<double>(allocations) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_InProcess_LaserScan_PublishToCallback)->Repetitions(5)->ReportAggregatesOnly(true);

// A fresh scan per publish, as a driver does: the only allocations must be the message's own.
void BM_InProcess_LaserScan_NewMessagePerPublish(benchmark::State& state) {
  ec::VirtualExecutor executor;
  ec::Bus bus(executor);
  ec::Context driver(config("driver"), bus);
  ec::Context filter(config("filter"), bus);
  float sum = 0;
  filter.subscribe<LaserScan>("/front/scan", [&](const std::shared_ptr<const LaserScan>& scan) {
    sum += scan->ranges()[180];
  });
  const auto publisher = driver.publisher<LaserScan>("/front/scan");
  const LaserScan templ = make_scan();
  for (int i = 0; i < 1000; ++i) {
    publisher.publish(std::make_shared<const LaserScan>(templ));
    executor.drain();
  }
  // What making one message costs on its own: shared_ptr block with the scan, ranges, intensities.
  std::size_t before = t_allocations;
  { benchmark::DoNotOptimize(std::make_shared<const LaserScan>(templ)); }
  const std::size_t message_allocations = t_allocations - before;
  std::size_t allocations = 0;
  for (auto _ : state) {
    before = t_allocations;
    publisher.publish(std::make_shared<const LaserScan>(templ));
    executor.drain();
    allocations += t_allocations - before;
  }
  benchmark::DoNotOptimize(sum);
  const double per_publish =
      static_cast<double>(allocations) / static_cast<double>(state.iterations());
  state.counters["allocs_per_publish"] = per_publish;
  state.counters["allocs_of_message"] = static_cast<double>(message_allocations);
  state.counters["allocs_by_transport"] = per_publish - static_cast<double>(message_allocations);
}
BENCHMARK(BM_InProcess_LaserScan_NewMessagePerPublish)->Repetitions(5)->ReportAggregatesOnly(true);

// ---- two processes over Fast DDS ------------------------------------------------------------

constexpr int kEngraisDomain = 171;  // each path on its own domain: no cross-talk, no
constexpr int kRawDomain = 172;      // discovery of the other's endpoints

ec::TopicQos bench_qos() {
  ec::TopicQos q;
  q.reliable = true;
  q.transient_local = false;
  q.depth = 10;
  return q;
}

template <class Qos>
void apply(Qos& q) {
  q.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = bench_qos().depth;
}

// A signal from whichever thread receives the pong to the benchmark thread; both paths use the
// same one, so the comparison is fair.
class Mailbox {
 public:
  void post() {
    {
      std::lock_guard lock(mutex_);
      ++count_;
    }
    cv_.notify_one();
  }
  // Waits until more than `seen` pongs arrived; false on timeout.
  bool wait_past(std::uint64_t seen, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return count_ > seen; });
  }
  std::uint64_t count() {
    std::lock_guard lock(mutex_);
    return count_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t count_ = 0;
};

// The pong side runs as a child process that dies with its parent.
class ChildProcess {
 public:
  explicit ChildProcess(const std::string& flag) {
    std::string self(4096, '\0');
    const ssize_t n = ::readlink("/proc/self/exe", self.data(), self.size() - 1);
    self.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
    pid_ = ::fork();
    if (pid_ == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      execl(self.c_str(), self.c_str(), flag.c_str(), static_cast<char*>(nullptr));
      std::_Exit(127);
    }
  }
  ~ChildProcess() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    for (int i = 0; i < 200; ++i) {
      if (::waitpid(pid_, nullptr, WNOHANG) == pid_) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

 private:
  pid_t pid_ = -1;
};

// A ping-pong partner: send() one ping, the pong posts to `pongs`.
class PingSide {
 public:
  virtual ~PingSide() = default;
  virtual void send() = 0;
  Mailbox pongs;
};

// The Engrais path: a Bus on a RealTimeExecutor whose thread runs the pong callback, and a
// DdsBridge that exports /bench/ping and imports /bench/pong.
class EngraisPing final : public PingSide {
 public:
  EngraisPing() : child_("--pong-engrais"), bus_(executor_) {
    ping_ = &bus_.declare("/bench/ping", ec::type_support_for<LaserScan>(), "ping",
                          ec::Endpoint::kPublisher, "bench");
    ec::Topic& pong = bus_.declare("/bench/pong", ec::type_support_for<LaserScan>(), "ping",
                                   ec::Endpoint::kSubscriber, "bench");
    pong.add_subscriber([this](const std::shared_ptr<const void>&) { pongs.post(); });
    ec::DdsSettings settings;
    settings.domain_id = kEngraisDomain;
    settings.participant_name = "bench/engrais/ping";
    settings.loopback_only = true;
    bridge_ = std::make_unique<ec::DdsBridge>(settings, nullptr, executor_.clock());
    bridge_->export_topic(*ping_, bench_qos());
    bridge_->import_topic(pong, bench_qos());
    runner_ = std::thread([this] { executor_.run_until(ec::Time::max()); });
  }
  ~EngraisPing() override {
    executor_.request_stop(0);
    runner_.join();
    bridge_.reset();
  }
  void send() override { ping_->publish(scan_); }

 private:
  ChildProcess child_;
  ec::RealTimeExecutor executor_;
  ec::Bus bus_;
  ec::Topic* ping_ = nullptr;
  std::unique_ptr<ec::DdsBridge> bridge_;
  std::thread runner_;
  std::shared_ptr<const void> scan_ = std::make_shared<const LaserScan>(make_scan());
};

int run_engrais_pong() {
  ec::RealTimeExecutor executor;
  ec::Bus bus(executor);
  ec::Topic& ping = bus.declare("/bench/ping", ec::type_support_for<LaserScan>(), "pong",
                                ec::Endpoint::kSubscriber, "bench");
  ec::Topic& pong = bus.declare("/bench/pong", ec::type_support_for<LaserScan>(), "pong",
                                ec::Endpoint::kPublisher, "bench");
  // Zero copy on this side too: the received scan object is what gets written back.
  ping.add_subscriber([&pong](const std::shared_ptr<const void>& scan) { pong.publish(scan); });
  ec::DdsSettings settings;
  settings.domain_id = kEngraisDomain;
  settings.participant_name = "bench/engrais/pong";
  settings.loopback_only = true;
  ec::DdsBridge bridge(settings, nullptr, executor.clock());
  bridge.import_topic(ping, bench_qos());
  bridge.export_topic(pong, bench_qos());
  static ec::RealTimeExecutor* running = &executor;
  std::signal(SIGTERM, [](int) { running->request_stop(0); });
  executor.run_until(ec::Time::max());
  return 0;
}

// The raw path: one participant, a writer and a reader on the generated type support.
struct RawEndpoints {
  dds::DomainParticipant* participant = nullptr;
  dds::TypeSupport type{new sensor_msgs::msg::LaserScanPubSubType()};
  dds::DataWriter* writer = nullptr;
  dds::DataReader* reader = nullptr;

  RawEndpoints(const std::string& out, const std::string& in, dds::DataReaderListener* listener) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    dds::DomainParticipantQos pqos;
    factory->get_default_participant_qos(pqos);
    // The same restriction as the Engrais path: both measure loopback UDP, not the LAN.
    ec::restrict_to_loopback(pqos);
    ec::check_loopback_requirement(pqos, "bench/raw");
    participant = factory->create_participant(kRawDomain, pqos);
    type.register_type(participant);
    auto* publisher = participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    auto* subscriber = participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    auto* out_topic = participant->create_topic(out, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    auto* in_topic = participant->create_topic(in, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    dds::DataWriterQos wq = dds::DATAWRITER_QOS_DEFAULT;
    apply(wq);
    dds::DataReaderQos rq = dds::DATAREADER_QOS_DEFAULT;
    apply(rq);
    writer = publisher->create_datawriter(out_topic, wq);
    reader = subscriber->create_datareader(in_topic, rq, listener);
  }
  ~RawEndpoints() {
    participant->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
};

class RawPing final : public PingSide, private dds::DataReaderListener {
 public:
  RawPing() : child_("--pong-raw"), dds_("raw_ping", "raw_pong", this) {}
  void send() override { dds_.writer->write(&scan_); }

 private:
  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    while (reader->take_next_sample(&received_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) pongs.post();
    }
  }
  ChildProcess child_;
  LaserScan scan_ = make_scan();
  LaserScan received_;
  RawEndpoints dds_;  // last: its listener thread uses the members above
};

class RawPong final : private dds::DataReaderListener {
 public:
  RawPong() : dds_("raw_pong", "raw_ping", this) {}

 private:
  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    while (reader->take_next_sample(&scan_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) dds_.writer->write(&scan_);
    }
  }
  RawEndpoints dds_;
  LaserScan scan_;
};

int run_raw_pong() {
  static std::atomic<bool> stop{false};
  std::signal(SIGTERM, [](int) { stop.store(true); });
  RawPong pong;
  while (!stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return 0;
}

// Round-trip time of one ping, or a negative value when no pong came back in time.
double round_trip_us(PingSide& side, std::chrono::milliseconds timeout) {
  const std::uint64_t seen = side.pongs.count();
  const auto sent = SteadyClock::now();
  side.send();
  if (!side.pongs.wait_past(seen, timeout)) return -1;
  return std::chrono::duration<double, std::micro>(SteadyClock::now() - sent).count();
}

// Until discovery completes pings get lost (volatile durability); then warm up.
bool connect(PingSide& side) {
  const auto deadline = SteadyClock::now() + std::chrono::seconds(20);
  while (SteadyClock::now() < deadline) {
    if (round_trip_us(side, std::chrono::milliseconds(200)) >= 0) {
      for (int i = 0; i < 200; ++i) {
        if (round_trip_us(side, std::chrono::milliseconds(1000)) < 0) return false;
      }
      return true;
    }
  }
  return false;
}

// The two processes' endpoints live for the whole run; both sides are built before any timing.
struct TwoProcess {
  EngraisPing engrais;
  RawPing raw;
  bool engrais_ok = connect(engrais);
  bool raw_ok = connect(raw);
};

TwoProcess& two_process() {
  static TwoProcess instance;
  return instance;
}

void report(benchmark::State& state, const std::string& prefix, std::vector<double>& rtt) {
  const double median = percentile(rtt, 0.5);
  const double tail = p99(rtt);
  state.counters[prefix + "rtt_p50_us"] = median;
  state.counters[prefix + "rtt_p99_us"] = tail;
  state.counters[prefix + "oneway_p50_us"] = median / 2;
  state.counters[prefix + "oneway_p99_us"] = tail / 2;
}

// One Engrais and one raw round trip per iteration, alternating, so that the machine's load
// affects both alike; ratio = Engrais median / raw median.
void BM_TwoProcess_LaserScan_EngraisVsRawFastDds(benchmark::State& state) {
  TwoProcess& tp = two_process();
  if (!tp.engrais_ok || !tp.raw_ok) {
    state.SkipWithError(tp.engrais_ok ? "raw Fast DDS pong never answered"
                                      : "Engrais pong never answered");
    return;
  }
  std::vector<double> engrais, raw;
  engrais.reserve(static_cast<std::size_t>(state.max_iterations));
  raw.reserve(static_cast<std::size_t>(state.max_iterations));
  for (auto _ : state) {
    const double e = round_trip_us(tp.engrais, std::chrono::milliseconds(1000));
    const double r = round_trip_us(tp.raw, std::chrono::milliseconds(1000));
    if (e < 0 || r < 0) {
      state.SkipWithError("a pong was lost");
      return;
    }
    engrais.push_back(e);
    raw.push_back(r);
  }
  report(state, "engrais_", engrais);
  report(state, "raw_", raw);
  state.counters["ratio_p50"] = percentile(engrais, 0.5) / percentile(raw, 0.5);
  state.counters["ratio_p99"] = p99(engrais) / p99(raw);
}
BENCHMARK(BM_TwoProcess_LaserScan_EngraisVsRawFastDds)
    ->Iterations(5000)
    ->Repetitions(3)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "--pong-engrais") == 0) return run_engrais_pong();
  if (argc >= 2 && std::strcmp(argv[1], "--pong-raw") == 0) return run_raw_pong();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
