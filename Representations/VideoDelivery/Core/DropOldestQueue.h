#pragma once
// A bounded queue between two pipeline stages. Offer never blocks: when the
// queue is full the oldest item is dropped and counted, so a stage that falls
// behind gets the freshest frames. Push blocks instead (back pressure).
// Close is final and wakes every waiter. (oneTBB's concurrent_bounded_queue
// has neither a sticky close nor an atomic drop-oldest, hence a mutex here.)
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>

namespace raysuite::video {

template <class T>
class DropOldestQueue {
public:
  explicit DropOldestQueue(std::size_t capacity) : Capacity_(capacity ? capacity : 1) {}

  /// Adds without waiting; returns how many old items were dropped for it.
  int Offer(T item) {
    int dropped = 0;
    {
      std::lock_guard<std::mutex> lock(Mutex_);
      if (Closed_) {
        return 0;
      }
      while (Items_.size() >= Capacity_) {
        Items_.pop_front();
        ++dropped;
      }
      Items_.push_back(std::move(item));
    }
    Dropped_ += static_cast<std::uint64_t>(dropped);
    NotEmpty_.notify_one();
    return dropped;
  }
  /// Adds, waiting for room; false when the queue was closed.
  bool Push(T item) {
    std::unique_lock<std::mutex> lock(Mutex_);
    NotFull_.wait(lock, [this] { return Closed_ || Items_.size() < Capacity_; });
    if (Closed_) {
      return false;
    }
    Items_.push_back(std::move(item));
    lock.unlock();
    NotEmpty_.notify_one();
    return true;
  }
  /// The next item, waiting; empty when the queue was closed.
  std::optional<T> Pop() {
    std::unique_lock<std::mutex> lock(Mutex_);
    NotEmpty_.wait(lock, [this] { return Closed_ || !Items_.empty(); });
    return TakeFront(lock);
  }
  /// The next item if one comes within `timeout`.
  template <class Duration>
  std::optional<T> PopFor(Duration timeout) {
    std::unique_lock<std::mutex> lock(Mutex_);
    NotEmpty_.wait_for(lock, timeout, [this] { return Closed_ || !Items_.empty(); });
    return TakeFront(lock);
  }
  void Close() {
    {
      std::lock_guard<std::mutex> lock(Mutex_);
      Closed_ = true;
      Items_.clear();
    }
    NotEmpty_.notify_all();
    NotFull_.notify_all();
  }
  std::uint64_t Dropped() const { return Dropped_; }
  std::size_t Size() const {
    std::lock_guard<std::mutex> lock(Mutex_);
    return Items_.size();
  }

private:
  std::optional<T> TakeFront(std::unique_lock<std::mutex>& lock) {
    if (Closed_ || Items_.empty()) {
      return std::nullopt;
    }
    std::optional<T> item(std::move(Items_.front()));
    Items_.pop_front();
    lock.unlock();
    NotFull_.notify_one();
    return item;
  }

  const std::size_t Capacity_;
  mutable std::mutex Mutex_;
  std::condition_variable NotEmpty_, NotFull_;
  std::deque<T> Items_;
  bool Closed_ = false;
  std::atomic<std::uint64_t> Dropped_{0};
};

}  // namespace raysuite::video
