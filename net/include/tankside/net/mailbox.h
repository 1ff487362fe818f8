#pragma once
// The two ways the station's consumers receive from the link (net/PROTOCOL.md, "Delivery"):
// - LatestMailbox keeps only the newest item: a camera frame that a newer one replaces before
//   it was taken is dropped and counted, never queued, so a slow consumer always gets the
//   newest picture.
// - BoundedQueue keeps every item in order up to its capacity; an item that finds it full is
//   dropped and counted (an overflow, which normal use must never see).
// Both are thread-safe and notify a shared WakeSignal, so one consumer can wait on several.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>

namespace tankside::net {

class WakeSignal {
 public:
  std::uint64_t generation() const {
    std::lock_guard lock(mutex_);
    return generation_;
  }
  void notify() {
    {
      std::lock_guard lock(mutex_);
      ++generation_;
    }
    cv_.notify_all();
  }
  // Waits until notify() was called after `seen` was read, or the timeout passes.
  bool waitChanged(std::uint64_t seen, std::chrono::microseconds timeout) const {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return generation_ != seen; });
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::uint64_t generation_ = 0;
};

template <typename T>
class LatestMailbox {
 public:
  explicit LatestMailbox(WakeSignal* signal = nullptr) : signal_(signal) {}

  // Returns true when an item not yet taken was replaced (and counted as dropped).
  bool put(T item) {
    bool replaced = false;
    {
      std::lock_guard lock(mutex_);
      replaced = item_.has_value();
      if (replaced) ++dropped_;
      item_ = std::move(item);
      ++put_;
    }
    if (signal_ != nullptr) signal_->notify();
    return replaced;
  }
  std::optional<T> take() {
    std::lock_guard lock(mutex_);
    std::optional<T> out = std::move(item_);
    item_.reset();
    return out;
  }
  // Looks without taking (for ordering by capture time).
  template <typename F>
  auto peek(F&& f) const {
    std::lock_guard lock(mutex_);
    return f(item_);
  }
  std::uint64_t dropped() const {
    std::lock_guard lock(mutex_);
    return dropped_;
  }
  std::uint64_t delivered() const {
    std::lock_guard lock(mutex_);
    return put_;
  }

 private:
  WakeSignal* signal_;
  mutable std::mutex mutex_;
  std::optional<T> item_;
  std::uint64_t dropped_ = 0;
  std::uint64_t put_ = 0;
};

template <typename T>
class BoundedQueue {
 public:
  explicit BoundedQueue(std::size_t capacity, WakeSignal* signal = nullptr)
      : capacity_(capacity == 0 ? 1 : capacity), signal_(signal) {}

  // False when the queue was full: the item is dropped and counted.
  bool push(T item) {
    {
      std::lock_guard lock(mutex_);
      if (items_.size() >= capacity_) {
        ++overflows_;
        return false;
      }
      items_.push_back(std::move(item));
    }
    if (signal_ != nullptr) signal_->notify();
    return true;
  }
  std::optional<T> pop() {
    std::lock_guard lock(mutex_);
    if (items_.empty()) return std::nullopt;
    T out = std::move(items_.front());
    items_.pop_front();
    return out;
  }
  template <typename F>
  auto peek(F&& f) const {
    std::lock_guard lock(mutex_);
    return f(items_.empty() ? nullptr : &items_.front());
  }
  std::size_t size() const {
    std::lock_guard lock(mutex_);
    return items_.size();
  }
  std::size_t capacity() const { return capacity_; }
  std::uint64_t overflows() const {
    std::lock_guard lock(mutex_);
    return overflows_;
  }

 private:
  std::size_t capacity_;
  WakeSignal* signal_;
  mutable std::mutex mutex_;
  std::deque<T> items_;
  std::uint64_t overflows_ = 0;
};

}  // namespace tankside::net
