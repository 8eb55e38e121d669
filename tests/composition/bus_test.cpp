// The in-process bus and the component registry.
#include <gtest/gtest.h>
#include "error_of.hpp"

#include "engrais/composition/component.hpp"
#include "engrais/composition/error.hpp"
#include "engrais/msgs/engrais_msgs.hpp"
#include "engrais/msgs/sensor_msgs.hpp"

namespace engrais::composition {
namespace {

using sensor_msgs::msg::LaserScan;

Context::Config config(const std::string& name) {
  Context::Config c;
  c.name = name;
  c.type = "test";
  c.origin = "g.yaml:" + std::to_string(name.size());
  c.log_sink = std::make_shared<MemorySink>();
  return c;
}

using engrais::composition::test_support::error_of;

TEST(Bus, SubscriberReceivesTheVeryPointerThatWasPublished) {
  VirtualExecutor executor;
  Bus bus(executor);
  Context producer(config("producer"), bus);
  Context consumer(config("consumer"), bus);
  const LaserScan* received = nullptr;
  long use_count_in_callback = 0;
  consumer.subscribe<LaserScan>("scan", [&](const std::shared_ptr<const LaserScan>& m) {
    received = m.get();
    use_count_in_callback = m.use_count();
  });
  auto publisher = producer.publisher<LaserScan>("scan");
  auto message = std::make_shared<LaserScan>();
  message->ranges(std::vector<float>(360, 1.5f));
  const LaserScan* sent = message.get();
  // The test keeps one owner: while the callback runs the bus and the callback hold others, and
  // once delivered the bus keeps none (nothing is copied, nothing is retained).
  const std::shared_ptr<const LaserScan> kept = message;
  publisher.publish(std::shared_ptr<const LaserScan>(std::move(message)));
  EXPECT_EQ(received, nullptr) << "delivery goes through the executor, not the publish call";
  EXPECT_GE(kept.use_count(), 2) << "the queued delivery owns the message";
  executor.drain();
  EXPECT_EQ(received, sent);
  EXPECT_GE(use_count_in_callback, 2) << "the callback's pointer shares the test's message";
  EXPECT_EQ(kept.use_count(), 1) << "the bus still holds the message after delivering it";
  EXPECT_EQ(bus.find("/scan")->type_name(), "sensor_msgs/msg/LaserScan");
}

TEST(Bus, SeveralSubscribersShareOneMessageInSubscriptionOrder) {
  VirtualExecutor executor;
  Bus bus(executor);
  Context producer(config("producer"), bus);
  std::vector<std::unique_ptr<Context>> consumers;
  std::vector<std::pair<int, const void*>> seen;
  for (int i = 0; i < 3; ++i) {
    consumers.push_back(std::make_unique<Context>(config("c" + std::to_string(i)), bus));
    consumers.back()->subscribe<LaserScan>(
        "/scan",
        [&seen, i](const std::shared_ptr<const LaserScan>& m) { seen.emplace_back(i, m.get()); });
  }
  auto publisher = producer.publisher<LaserScan>("scan");
  EXPECT_TRUE(publisher.has_local_subscribers());
  auto first = std::make_shared<const LaserScan>();
  auto second = std::make_shared<const LaserScan>();
  publisher.publish(first);
  publisher.publish(second);
  executor.drain();
  const std::vector<std::pair<int, const void*>> expected{{0, first.get()},  {1, first.get()},
                                                          {2, first.get()},  {0, second.get()},
                                                          {1, second.get()}, {2, second.get()}};
  EXPECT_EQ(seen, expected);
}

TEST(Bus, RemoteSinkGetsTheSamePointerSynchronously) {
  VirtualExecutor executor;
  Bus bus(executor);
  Context producer(config("producer"), bus);
  auto publisher = producer.publisher<LaserScan>("scan");
  const void* sunk = nullptr;
  bus.find("/scan")->add_remote_sink([&](const std::shared_ptr<const void>& m) { sunk = m.get(); });
  auto message = std::make_shared<const LaserScan>();
  publisher.publish(message);
  EXPECT_EQ(sunk, message.get());
  EXPECT_FALSE(publisher.has_local_subscribers());
}

TEST(Bus, TypeMismatchBetweenTwoComponentsNamesBoth) {
  VirtualExecutor executor;
  Bus bus(executor);
  Context counter(config("counter"), bus);
  Context lidar_sink(config("lidar_sink"), bus);
  counter.publisher<engrais_msgs::msg::Count>("/x");
  const std::string what = error_of([&] {
    lidar_sink.subscribe<LaserScan>("/x", [](const std::shared_ptr<const LaserScan>&) {});
  });
  EXPECT_NE(what.find("'lidar_sink'"), std::string::npos) << what;
  EXPECT_NE(what.find("'counter'"), std::string::npos) << what;
  EXPECT_NE(what.find("sensor_msgs/msg/LaserScan"), std::string::npos) << what;
  EXPECT_NE(what.find("engrais_msgs/msg/Count"), std::string::npos) << what;
  EXPECT_NE(what.find("'/x'"), std::string::npos) << what;
}

TEST(Bus, TypeMismatchAgainstTheTopicsSection) {
  VirtualExecutor executor;
  Bus bus(executor);
  bus.expect_type("/front/scan", "sensor_msgs/msg/LaserScan", "g.yaml:4:3 (topics section)");
  Context counter(config("counter"), bus);
  const std::string what =
      error_of([&] { counter.publisher<engrais_msgs::msg::Count>("/front/scan"); });
  EXPECT_NE(what.find("'counter'"), std::string::npos) << what;
  EXPECT_NE(what.find("g.yaml:4:3 (topics section)"), std::string::npos) << what;
  EXPECT_NE(what.find("declared it as sensor_msgs/msg/LaserScan"), std::string::npos) << what;
  // The declared type itself is accepted.
  Context scan(config("scan"), bus);
  EXPECT_NO_THROW(scan.publisher<LaserScan>("/front/scan"));
}

TEST(Bus, RemapAndRelativeNames) {
  VirtualExecutor executor;
  Bus bus(executor);
  auto c = config("filter");
  c.remaps["in"] = "/front/scan";
  Context context(c, bus);
  EXPECT_EQ(context.resolve("in"), "/front/scan");
  EXPECT_EQ(context.resolve("out"), "/out");
  EXPECT_EQ(context.resolve("/abs"), "/abs");
  EXPECT_THROW(bus.declare("relative", type_support_for<LaserScan>(), "filter",
                           Endpoint::kPublisher, "here"),
               GraphError);
}

TEST(Registry, UnknownTypeListsTheKnownOnes) {
  VirtualExecutor executor;
  Bus bus(executor);
  Context context(config("x"), bus);
  const std::string what =
      error_of([&] { Registry::global().create("engrais::DemoCountr", context, "g.yaml:9:11"); });
  EXPECT_NE(what.find("g.yaml:9:11"), std::string::npos) << what;
  EXPECT_NE(what.find("unknown component type 'engrais::DemoCountr'"), std::string::npos) << what;
  EXPECT_NE(what.find("engrais::DemoCounter"), std::string::npos) << what;
  EXPECT_NE(what.find("engrais::DemoChecker"), std::string::npos) << what;
}

TEST(Registry, DemoComponentsAreRegistered) {
  EXPECT_TRUE(Registry::global().contains("engrais::DemoCounter"));
  EXPECT_TRUE(Registry::global().contains("engrais::DemoChecker"));
  EXPECT_FALSE(Registry::global().contains("nope"));
}

}  // namespace
}  // namespace engrais::composition
