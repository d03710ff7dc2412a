// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace raysuite::tv
{

/// One thread at the lowest scheduling priority (Linux SCHED_IDLE) that may
/// run on every core: the system gives it only a core nothing else wants.
/// Ranks that share a machine's cores, one core each, give it the time a
/// rank waits for the others, which a static split of the volume always
/// leaves (the rank with less of the visible volume finishes first). Kept
/// from frame to frame (not a thread started per frame). Elsewhere
/// than on Linux its priority cannot be lowered, so it is not Available():
/// callers leave it out (it would take a rank's core from the rank).
class IdleCoreWorker
{
public:
  IdleCoreWorker();
  ~IdleCoreWorker();
  IdleCoreWorker(const IdleCoreWorker&) = delete;
  IdleCoreWorker& operator=(const IdleCoreWorker&) = delete;

  static bool Available();
  /// Runs job on the thread; Wait() for it before the next (Wait throws
  /// what the job threw).
  void Start(std::function<void()> job);
  void Wait();

  /// For the job: spins for span and says whether the thread kept its core
  /// all along (no gap over 50 us between two looks at the clock). Even at
  /// this priority a thread gets a slice of a busy core now and then (some
  /// 3 ms a second); a task begun in one would wait for that core to free,
  /// up to the end of the frame.
  static bool KeptCoreFor(std::chrono::microseconds span);
  /// For the job: the thread's own processor time (steady_clock minus it
  /// grows while the thread waits for a core).
  static std::chrono::nanoseconds ThreadTime();

private:
  void Loop();
  std::mutex Lock;
  std::condition_variable Changed;
  std::function<void()> Job;
  bool Busy = false, Stop = false;
  std::exception_ptr Failed;
  std::thread Thread; // last: started once the rest is there
};

} // namespace raysuite::tv
