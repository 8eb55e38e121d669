// Ordering and timing of the virtual-clock and real-time executors.
#include <gtest/gtest.h>

#include <thread>

#include "engrais/composition/component.hpp"
#include "engrais/composition/graph.hpp"
#include "engrais/composition/host.hpp"

namespace engrais::composition {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

struct Recorder {
  std::vector<std::string> events;
  void operator()(const std::string& e) { events.push_back(e); }
};

// A subscriber callback as the bus would hold it.
MessageCallback recording(Recorder& rec, const std::string& tag) {
  return [&rec, tag](const std::shared_ptr<const void>& m) {
    rec(tag + ":" + std::to_string(*static_cast<const int*>(m.get())));
  };
}

TEST(VirtualExecutor, MessagesPublishedInATimerAreDeliveredBeforeTheNextTimer) {
  VirtualExecutor ex;
  Recorder rec;
  const MessageCallback sub = recording(rec, "msg");
  int n = 0;
  // Both timers are due at the same instants; A's message must arrive before B runs.
  ex.add_timer(milliseconds(10), [&] {
    rec("A@" + std::to_string(ex.now().count() / 1'000'000));
    ex.post(Delivery{&sub, std::make_shared<const int>(++n)});
  });
  ex.add_timer(milliseconds(10), [&] { rec("B@" + std::to_string(ex.now().count() / 1'000'000)); });
  ex.run_until(milliseconds(20));
  const std::vector<std::string> expected{"A@10", "msg:1", "B@10", "A@20", "msg:2", "B@20"};
  EXPECT_EQ(rec.events, expected);
}

TEST(VirtualExecutor, EqualDueTimesFireInCreationOrder) {
  VirtualExecutor ex;
  Recorder rec;
  // Periods 1, 2 and 3: at t = 6 all three are due, after different numbers of reschedules.
  ex.add_timer(seconds(1), [&] { rec("p1@" + std::to_string(ex.now().count() / 1'000'000'000)); });
  ex.add_timer(seconds(2), [&] { rec("p2@" + std::to_string(ex.now().count() / 1'000'000'000)); });
  ex.add_timer(seconds(3), [&] { rec("p3@" + std::to_string(ex.now().count() / 1'000'000'000)); });
  ex.run_until(seconds(6));
  const std::vector<std::string> expected{"p1@1", "p1@2", "p2@2", "p1@3", "p3@3", "p1@4",
                                          "p2@4", "p1@5", "p1@6", "p2@6", "p3@6"};
  EXPECT_EQ(rec.events, expected);
}

TEST(VirtualExecutor, TimeJumpsStraightToTheNextTimer) {
  VirtualExecutor ex;
  std::vector<Time> fired;
  ex.add_timer(seconds(10), [&] { fired.push_back(ex.now()); });
  EXPECT_FALSE(ex.run_until(seconds(35)));
  EXPECT_EQ(fired, (std::vector<Time>{seconds(10), seconds(20), seconds(30)}));
  EXPECT_EQ(ex.now(), seconds(35));
  // A timer added later counts from the current time.
  ex.add_timer(seconds(1), [&] { fired.push_back(ex.now() + Duration{1}); });
  ex.run_until(seconds(36));
  EXPECT_EQ(fired.back(), seconds(36) + Duration{1});
}

TEST(VirtualExecutor, CancelInsideAndOutsideACallback) {
  VirtualExecutor ex;
  int self_cancelling = 0, cancelled_before = 0, other = 0;
  TimerQueue::Id self = 0;
  self = ex.add_timer(seconds(1), [&] {
    if (++self_cancelling == 3) ex.cancel_timer(self);
  });
  const auto victim = ex.add_timer(seconds(1), [&] { ++cancelled_before; });
  ex.add_timer(seconds(1), [&] { ++other; });
  ex.cancel_timer(victim);
  ex.run_until(seconds(10));
  EXPECT_EQ(self_cancelling, 3);
  EXPECT_EQ(cancelled_before, 0);
  EXPECT_EQ(other, 10);
  ex.cancel_timer(12345);  // unknown ids are ignored
}

TEST(VirtualExecutor, AddingTimersInsideACallbackIsSafe) {
  // Adding timers from a running callback grows the timer table; the running callback must not
  // be moved underneath itself.
  VirtualExecutor ex;
  std::string tag(64, 'x');  // a capture too big for std::function's small buffer
  int added = 0, fired = 0;
  ex.add_timer(seconds(1), [&, tag] {
    for (int i = 0; i < 100; ++i) {
      ++added;
      const auto id = ex.add_timer(seconds(1), [&] { ++fired; });
      ex.cancel_timer(id);
    }
    EXPECT_EQ(tag.size(), 64u);
  });
  ex.run_until(seconds(3));
  EXPECT_EQ(added, 300);
  EXPECT_EQ(fired, 0);
}

TEST(VirtualExecutor, RunUntilBoundaries) {
  VirtualExecutor ex;
  Recorder rec;
  const MessageCallback sub = recording(rec, "msg");
  ex.post(Delivery{&sub, std::make_shared<const int>(0)});
  ex.add_timer(seconds(5), [&] {
    rec("t@" + std::to_string(ex.now().count() / 1'000'000'000));
    ex.post(Delivery{&sub, std::make_shared<const int>(1)});
  });
  // Nothing due yet: the queued message is delivered and time moves to the end.
  EXPECT_FALSE(ex.run_until(seconds(4)));
  EXPECT_EQ(rec.events, (std::vector<std::string>{"msg:0"}));
  EXPECT_EQ(ex.now(), seconds(4));
  // A timer due exactly at the end fires, and what it publishes is delivered in the same call.
  ex.run_until(seconds(5));
  EXPECT_EQ(rec.events, (std::vector<std::string>{"msg:0", "t@5", "msg:1"}));
  EXPECT_EQ(ex.now(), seconds(5));
  // An end in the past never moves time backwards.
  ex.run_until(seconds(1));
  EXPECT_EQ(ex.now(), seconds(5));
  // One nanosecond before the next due time: nothing fires.
  ex.run_until(seconds(10) - Duration{1});
  EXPECT_EQ(rec.events.size(), 3u);
  ex.run_until(seconds(10));
  EXPECT_EQ(rec.events.size(), 5u);
}

TEST(VirtualExecutor, StopRequestEndsTheRunWithItsCode) {
  VirtualExecutor ex;
  int fired = 0;
  ex.add_timer(seconds(1), [&] {
    if (++fired == 4) ex.request_stop(3);
  });
  EXPECT_TRUE(ex.run_until(seconds(100)));
  EXPECT_EQ(fired, 4);
  EXPECT_EQ(ex.now(), seconds(4));
  EXPECT_EQ(ex.exit_code(), 3);
  EXPECT_TRUE(ex.run_until(seconds(200)));
  EXPECT_EQ(fired, 4);
}

TEST(DeliveryRing, KeepsFifoOrderWhileGrowingAndWrapping) {
  DeliveryRing ring;
  int next_in = 0, next_out = 0;
  for (int round = 0; round < 50; ++round) {
    for (int i = 0; i < 37; ++i)
      ring.push(Delivery{nullptr, std::make_shared<const int>(next_in++)});
    for (int i = 0; i < 30; ++i)
      EXPECT_EQ(*static_cast<const int*>(ring.pop().message.get()), next_out++);
  }
  while (!ring.empty()) EXPECT_EQ(*static_cast<const int*>(ring.pop().message.get()), next_out++);
  EXPECT_EQ(next_in, next_out);
}

TEST(DeliveryRing, ReportsItsPeakAndSlotsAfterDraining) {
  DeliveryRing ring;
  for (int i = 0; i < 100; ++i) ring.push(Delivery{nullptr, std::make_shared<const int>(i)});
  for (int i = 0; i < 100; ++i) ring.pop();
  for (int i = 0; i < 5; ++i) ring.push(Delivery{nullptr, std::make_shared<const int>(i)});
  EXPECT_EQ(ring.size(), 5u);
  EXPECT_EQ(ring.peak(), 100u);
  EXPECT_EQ(ring.capacity(), 128u);  // 64 slots doubled once
}

// A soak reads these: the graph's queues at the end of a run, and that no DDS endpoint exists
// when the whole graph runs in one process.
TEST(Host, QueueReportGivesTheExecutorsQueuesAndNoDds) {
  const GraphSpec graph = parse_graph(
      "graph: {name: q, seed: 1, clock: virtual}\n"
      "components:\n"
      "  - {name: fast, type: engrais::DemoCounter, parameters: {count: 50, period: 0.003},\n"
      "     remap: {count: /a}}\n"
      "  - {name: check, type: engrais::DemoChecker, parameters: {expected: 50},\n"
      "     remap: {count: /a}}\n",
      "q.yaml");
  HostOptions options;
  options.log_sink = std::make_shared<MemorySink>();
  Host host(graph, options);
  ASSERT_EQ(host.run(), 0);
  const QueueStats q = host.executor().queue_stats();
  EXPECT_EQ(q.deliveries, 0u);
  EXPECT_EQ(q.deliveries_peak, 1u);  // each count is delivered before the next timer
  EXPECT_EQ(q.delivery_slots, 64u);
  EXPECT_GE(q.timers_created, 2u);
  const std::string report = host.queue_report();
  EXPECT_NE(report.find("deliveries queued 0 (peak 1, 64 slots)"), std::string::npos) << report;
  EXPECT_NE(report.find("DDS none"), std::string::npos) << report;
}

std::vector<std::string> run_demo_log(const GraphSpec& graph) {
  auto sink = std::make_shared<MemorySink>();
  HostOptions options;
  options.log_sink = sink;
  Host host(graph, options);
  EXPECT_EQ(host.run(), 0);
  std::vector<std::string> log;
  for (const auto& e : sink->entries()) {
    log.push_back(std::to_string(e.stamp.count()) + " " + std::string(to_string(e.level)) + " " +
                  e.source + ": " + e.text);
  }
  return log;
}

TEST(VirtualExecutor, TwoIdenticalRunsGiveIdenticalEventLogs) {
  GraphSpec graph = parse_graph(
      "graph: {name: repro, seed: 42, clock: virtual}\n"
      "components:\n"
      "  - {name: fast, type: engrais::DemoCounter, parameters: {count: 50, period: 0.003},\n"
      "     remap: {count: /a}}\n"
      "  - {name: slow, type: engrais::DemoCounter, parameters: {count: 20, period: 0.007},\n"
      "     remap: {count: /b}}\n"
      "  - {name: echo_a, type: test::Echo, remap: {count: /a}}\n"
      "  - {name: echo_b, type: test::Echo, remap: {count: /b}}\n"
      "  - {name: check, type: engrais::DemoChecker, parameters: {expected: 50},\n"
      "     remap: {count: /a}}\n",
      "repro.yaml");
  const auto first = run_demo_log(graph);
  const auto second = run_demo_log(graph);
  ASSERT_GT(first.size(), 70u);
  EXPECT_EQ(first, second);
  EXPECT_NE(first.back().find("OK: received 50 of 50"), std::string::npos) << first.back();
}

TEST(RealTimeExecutor, PostFromAnotherThreadIsDelivered) {
  RealTimeExecutor ex;
  std::thread::id callback_thread;
  int value = 0;
  const MessageCallback sub = [&](const std::shared_ptr<const void>& m) {
    callback_thread = std::this_thread::get_id();
    value = *static_cast<const int*>(m.get());
    ex.request_stop(7);
  };
  std::thread poster([&] {
    std::this_thread::sleep_for(milliseconds(20));
    ex.post(Delivery{&sub, std::make_shared<const int>(41)});
  });
  const auto start = std::chrono::steady_clock::now();
  ex.run_until(ex.now() + seconds(10));
  const auto took = std::chrono::steady_clock::now() - start;
  poster.join();
  EXPECT_EQ(value, 41);
  EXPECT_EQ(callback_thread, std::this_thread::get_id());
  EXPECT_EQ(ex.exit_code(), 7);
  EXPECT_LT(took, seconds(2));
}

TEST(RealTimeExecutor, RequestStopFromAnotherThreadReturnsPromptly) {
  RealTimeExecutor ex;
  int ticks = 0;
  ex.add_timer(milliseconds(5), [&] { ++ticks; });
  std::thread stopper([&] {
    std::this_thread::sleep_for(milliseconds(100));
    ex.request_stop(0);
  });
  const auto start = std::chrono::steady_clock::now();
  ex.run_until(ex.now() + seconds(30));
  const auto took = std::chrono::steady_clock::now() - start;
  stopper.join();
  EXPECT_LT(took, seconds(2));
  EXPECT_GE(took, milliseconds(90));
  EXPECT_GT(ticks, 2);
}

TEST(RealTimeExecutor, RunUntilReturnsAtTheDeadline) {
  RealTimeExecutor ex;
  const auto start = std::chrono::steady_clock::now();
  ex.run_until(ex.now() + milliseconds(120));
  const auto took = std::chrono::steady_clock::now() - start;
  EXPECT_GE(took, milliseconds(110));
  EXPECT_LT(took, seconds(2));
  EXPECT_EQ(ex.exit_code(), 0);
}

}  // namespace
}  // namespace engrais::composition
