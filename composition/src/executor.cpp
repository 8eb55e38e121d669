#include "engrais/composition/executor.hpp"

#include <algorithm>

namespace engrais::composition {

void DeliveryRing::push(Delivery d) {
  if (size_ == slots_.size()) {
    std::vector<Delivery> grown(slots_.empty() ? 64 : slots_.size() * 2);
    for (std::size_t i = 0; i < size_; ++i)
      grown[i] = std::move(slots_[(head_ + i) % slots_.size()]);
    slots_ = std::move(grown);
    head_ = 0;
  }
  slots_[(head_ + size_) % slots_.size()] = std::move(d);
  ++size_;
  peak_ = std::max(peak_, size_);
}

Delivery DeliveryRing::pop() {
  Delivery d = std::move(slots_[head_]);
  slots_[head_] = Delivery{};
  head_ = (head_ + 1) % slots_.size();
  --size_;
  return d;
}

TimerQueue::Id TimerQueue::add(Time first_due, Duration period, std::function<void()> callback) {
  const Id id = states_.size();
  states_.push_back({period, std::move(callback), false});
  heap_.push({first_due, order_++, id});
  return id;
}

void TimerQueue::cancel(Id id) {
  if (id < states_.size()) states_[id].cancelled = true;
}

bool TimerQueue::empty() {
  while (!heap_.empty() && states_[heap_.top().id].cancelled) heap_.pop();
  return heap_.empty();
}

Time TimerQueue::next_due() {
  empty();
  return heap_.top().due;
}

std::function<void()>* TimerQueue::pop_due() {
  while (!heap_.empty()) {
    Entry e = heap_.top();
    heap_.pop();
    State& s = states_[e.id];
    if (s.cancelled) continue;
    heap_.push({e.due + s.period, e.order, e.id});
    return &s.callback;
  }
  return nullptr;
}

// ---------------------------------------------------------------------------------------------

TimerQueue::Id VirtualExecutor::add_timer(Duration period, std::function<void()> callback) {
  return timers_.add(now_ + period, period, std::move(callback));
}

void VirtualExecutor::request_stop(int exit_code) {
  exit_code_.store(exit_code);
  stop_.store(true);
}

QueueStats VirtualExecutor::queue_stats() const {
  return {deliveries_.size(), deliveries_.peak(), deliveries_.capacity(), timers_.scheduled(),
          timers_.created()};
}

void VirtualExecutor::drain() {
  while (!deliveries_.empty() && !stop_.load(std::memory_order_relaxed)) {
    Delivery d = deliveries_.pop();
    (*d.callback)(d.message);
  }
}

bool VirtualExecutor::run_until(Time end) {
  while (!stop_.load(std::memory_order_relaxed)) {
    drain();
    if (stop_.load(std::memory_order_relaxed)) break;
    // Skip cancelled timers before reading the next due time.
    if (timers_.empty() || timers_.next_due() > end) {
      now_ = std::max(now_, end);
      break;
    }
    now_ = timers_.next_due();
    if (auto* callback = timers_.pop_due()) (*callback)();
  }
  return stop_.load();
}

// ---------------------------------------------------------------------------------------------

RealTimeExecutor::RealTimeExecutor()
    : steady_start_(std::chrono::steady_clock::now()),
      epoch_offset_(
          std::chrono::duration_cast<Time>(std::chrono::system_clock::now().time_since_epoch())) {}

Time RealTimeExecutor::now() const {
  return epoch_offset_ +
         std::chrono::duration_cast<Time>(std::chrono::steady_clock::now() - steady_start_);
}

TimerQueue::Id RealTimeExecutor::add_timer(Duration period, std::function<void()> callback) {
  return timers_.add(now() + period, period, std::move(callback));
}

void RealTimeExecutor::cancel_timer(TimerQueue::Id id) {
  timers_.cancel(id);
}

void RealTimeExecutor::post(Delivery delivery) {
  {
    std::lock_guard lock(mutex_);
    incoming_.push(std::move(delivery));
  }
  wake_.notify_one();
}

QueueStats RealTimeExecutor::queue_stats() const {
  std::lock_guard lock(mutex_);
  return {incoming_.size(), incoming_.peak(), incoming_.capacity(), timers_.scheduled(),
          timers_.created()};
}

void RealTimeExecutor::request_stop(int exit_code) {
  exit_code_.store(exit_code);
  stop_.store(true);
  // No lock here: this may run in a signal handler. The loop polls stop_ at least every 50 ms.
  wake_.notify_all();
}

void RealTimeExecutor::run_until(Time until) {
  constexpr Duration kPoll = std::chrono::milliseconds(50);
  while (!stop_.load()) {
    Delivery next;
    bool have_delivery = false;
    {
      std::unique_lock lock(mutex_);
      if (incoming_.empty()) {
        Time wake_at = until;
        if (!timers_.empty()) wake_at = std::min(wake_at, timers_.next_due());
        const Duration wait = std::min(kPoll, std::max(Duration{0}, wake_at - now()));
        if (wait > Duration{0})
          wake_.wait_for(lock, wait, [&] { return !incoming_.empty() || stop_.load(); });
      }
      if (!incoming_.empty()) {
        next = incoming_.pop();
        have_delivery = true;
      }
    }
    if (stop_.load()) break;
    if (have_delivery) {
      (*next.callback)(next.message);
      continue;
    }
    const Time t = now();
    if (!timers_.empty() && timers_.next_due() <= t) {
      if (auto* callback = timers_.pop_due()) (*callback)();
      continue;
    }
    if (t >= until) break;
  }
}

}  // namespace engrais::composition
