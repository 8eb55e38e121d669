#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <queue>
#include <vector>

#include "engrais/composition/clock.hpp"

namespace engrais::composition {

// One message waiting for one subscriber callback.
struct Delivery {
  const std::function<void(const std::shared_ptr<const void>&)>* callback = nullptr;
  std::shared_ptr<const void> message;
};

// A growable FIFO of deliveries that reuses its storage, so that steady-state publishing allocates
// nothing (std::deque frees and reallocates its blocks as it drains).
class DeliveryRing {
 public:
  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  // The most ever queued at once, and the slots held (it never shrinks): a soak reads both.
  std::size_t peak() const { return peak_; }
  std::size_t capacity() const { return slots_.size(); }
  void push(Delivery d);
  Delivery pop();

 private:
  std::vector<Delivery> slots_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::size_t peak_ = 0;
};

// Timers ordered by (due time, creation order): equal due times fire in the order the timers were
// created, which keeps a run reproducible.
class TimerQueue {
 public:
  using Id = std::size_t;
  Id add(Time first_due, Duration period, std::function<void()> callback);
  void cancel(Id id);
  // Both drop cancelled timers from the front first, so next_due() is a timer that will fire.
  bool empty();
  Time next_due();
  // Pops the earliest timer, reschedules it one period later and returns its callback.
  std::function<void()>* pop_due();
  // Heap entries (cancelled ones not yet dropped included) and timers ever added.
  std::size_t scheduled() const { return heap_.size(); }
  std::size_t created() const { return states_.size(); }

 private:
  struct Entry {
    Time due;
    std::uint64_t order;  // creation order of the timer, kept across reschedules
    Id id;
    bool operator>(const Entry& o) const { return due != o.due ? due > o.due : order > o.order; }
  };
  struct State {
    Duration period;
    std::function<void()> callback;
    bool cancelled = false;
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap_;
  // A deque: pop_due() hands out a pointer to a callback that may add timers while it runs, and
  // push_back on a deque never moves the existing elements.
  std::deque<State> states_;
  std::uint64_t order_ = 0;
};

// What the executor holds queued: a graph whose queues grow while it runs is falling behind or
// leaking. Deliveries: messages waiting for a subscriber callback; timers: scheduled entries.
struct QueueStats {
  std::size_t deliveries = 0;
  std::size_t deliveries_peak = 0;
  std::size_t delivery_slots = 0;
  std::size_t timers_scheduled = 0;
  std::size_t timers_created = 0;
};

class Executor {
 public:
  virtual ~Executor() = default;
  virtual const Clock& clock() const = 0;
  // Timers and start-up run on the executor's thread only.
  virtual TimerQueue::Id add_timer(Duration period, std::function<void()> callback) = 0;
  virtual void cancel_timer(TimerQueue::Id id) = 0;
  // Queues a message for a subscriber; thread-safe for the real-time executor (Fast DDS threads).
  virtual void post(Delivery delivery) = 0;
  // Asks the run loop to return; thread- and signal-handler-safe.
  virtual void request_stop(int exit_code) = 0;
  virtual int exit_code() const = 0;
  // From the executor's thread (a timer callback) or once it has stopped running.
  virtual QueueStats queue_stats() const = 0;
};

// Deterministic single-threaded executor on a virtual clock. Queued messages are delivered first,
// in publication order, at the current time; then time jumps to the next due timer. Nothing
// depends on the wall clock, so a run with the same graph and seed is identical bit for bit, and
// it runs as fast as the CPU allows.
class VirtualExecutor final : public Executor, private Clock {
 public:
  const Clock& clock() const override { return *this; }
  Time now() const override { return now_; }
  TimerQueue::Id add_timer(Duration period, std::function<void()> callback) override;
  void cancel_timer(TimerQueue::Id id) override { timers_.cancel(id); }
  void post(Delivery delivery) override { deliveries_.push(std::move(delivery)); }
  void request_stop(int exit_code) override;
  int exit_code() const override { return exit_code_.load(); }

  // Runs every event due at or before `end` (or until a stop request); returns true when stopped.
  bool run_until(Time end);
  // Delivers every queued message at the current time without advancing it.
  void drain();
  bool stopped() const { return stop_.load(); }
  QueueStats queue_stats() const override;

 private:
  Time now_{0};
  DeliveryRing deliveries_;
  TimerQueue timers_;
  std::atomic<bool> stop_{false};
  std::atomic<int> exit_code_{0};
};

// Real-time executor on the steady clock, for the robot and for graphs split across processes.
// One thread runs every callback; Fast DDS listener threads only post deliveries.
class RealTimeExecutor final : public Executor, private Clock {
 public:
  RealTimeExecutor();
  const Clock& clock() const override { return *this; }
  // Steady time shifted to the Unix epoch once at start-up: monotonic, yet comparable across
  // boards whose system clocks are synchronised.
  Time now() const override;
  TimerQueue::Id add_timer(Duration period, std::function<void()> callback) override;
  void cancel_timer(TimerQueue::Id id) override;
  void post(Delivery delivery) override;
  void request_stop(int exit_code) override;
  int exit_code() const override { return exit_code_.load(); }

  // Runs until a stop request or until `until` on this clock.
  void run_until(Time until);
  QueueStats queue_stats() const override;

 private:
  std::chrono::steady_clock::time_point steady_start_;
  Time epoch_offset_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  DeliveryRing incoming_;  // guarded by mutex_
  TimerQueue timers_;      // executor thread only
  std::atomic<bool> stop_{false};
  std::atomic<int> exit_code_{0};
};

}  // namespace engrais::composition
