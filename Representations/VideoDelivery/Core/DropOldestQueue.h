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

namespace raysuite::video
{

template <class T>
class DropOldestQueue
{
public:
  explicit DropOldestQueue(std::size_t capacity)
    : Capacity(capacity ? capacity : 1)
  {
  }

  /// Adds without waiting; returns how many old items were dropped for it.
  int Offer(T item)
  {
    int dropped = 0;
    {
      std::lock_guard<std::mutex> lock(Mutex);
      if (Closed)
      {
        return 0;
      }
      while (Items.size() >= Capacity)
      {
        Items.pop_front();
        ++dropped;
      }
      Items.push_back(std::move(item));
    }
    Dropped += static_cast<std::uint64_t>(dropped);
    NotEmpty.notify_one();
    return dropped;
  }
  /// Adds, waiting for room; false when the queue was closed.
  bool Push(T item)
  {
    std::unique_lock<std::mutex> lock(Mutex);
    NotFull.wait(lock, [this] { return Closed || Items.size() < Capacity; });
    if (Closed)
    {
      return false;
    }
    Items.push_back(std::move(item));
    lock.unlock();
    NotEmpty.notify_one();
    return true;
  }
  /// The next item, waiting; empty when the queue was closed.
  std::optional<T> Pop()
  {
    std::unique_lock<std::mutex> lock(Mutex);
    NotEmpty.wait(lock, [this] { return Closed || !Items.empty(); });
    return TakeFront(lock);
  }
  /// The next item if one comes within `timeout`.
  template <class Duration>
  std::optional<T> PopFor(Duration timeout)
  {
    std::unique_lock<std::mutex> lock(Mutex);
    NotEmpty.wait_for(lock, timeout, [this] { return Closed || !Items.empty(); });
    return TakeFront(lock);
  }
  void Close()
  {
    {
      std::lock_guard<std::mutex> lock(Mutex);
      Closed = true;
      Items.clear();
    }
    NotEmpty.notify_all();
    NotFull.notify_all();
  }
  std::uint64_t GetDropped() const { return Dropped; }
  std::size_t Size() const
  {
    std::lock_guard<std::mutex> lock(Mutex);
    return Items.size();
  }

private:
  std::optional<T> TakeFront(std::unique_lock<std::mutex>& lock)
  {
    if (Closed || Items.empty())
    {
      return std::nullopt;
    }
    std::optional<T> item(std::move(Items.front()));
    Items.pop_front();
    lock.unlock();
    NotFull.notify_one();
    return item;
  }

  const std::size_t Capacity;
  mutable std::mutex Mutex;
  std::condition_variable NotEmpty, NotFull;
  std::deque<T> Items;
  bool Closed = false;
  std::atomic<std::uint64_t> Dropped{ 0 };
};

} // namespace raysuite::video
