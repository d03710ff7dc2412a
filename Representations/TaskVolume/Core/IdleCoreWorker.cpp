// SPDX-License-Identifier: BSD-3-Clause
#include "IdleCoreWorker.h"

#include <ctime>
#include <exception>
#include <utility>

#ifdef __linux__
#include <pthread.h>
#include <sched.h>
#include <unistd.h>
#endif

namespace raysuite::tv
{

bool IdleCoreWorker::Available()
{
#ifdef __linux__
  return true;
#else
  return false;
#endif
}

IdleCoreWorker::IdleCoreWorker()
  : Thread([this] { Loop(); })
{
}

IdleCoreWorker::~IdleCoreWorker()
{
  {
    std::lock_guard<std::mutex> hold(Lock);
    Stop = true;
  }
  Changed.notify_all();
  Thread.join();
}

void IdleCoreWorker::Start(std::function<void()> job)
{
  {
    std::lock_guard<std::mutex> hold(Lock);
    Job = std::move(job);
    Busy = true;
  }
  Changed.notify_all();
}

void IdleCoreWorker::Wait()
{
  std::unique_lock<std::mutex> hold(Lock);
  Changed.wait(hold, [this] { return !Busy; });
  if (Failed)
    std::rethrow_exception(std::exchange(Failed, nullptr));
}

void IdleCoreWorker::Loop()
{
#ifdef __linux__
  // Every core, not only the one mpiexec bound this rank to: the point is
  // the cores of the other ranks.
  sched_param none{};
  pthread_setschedparam(pthread_self(), SCHED_IDLE, &none);
  cpu_set_t cores;
  CPU_ZERO(&cores);
  const long count = sysconf(_SC_NPROCESSORS_ONLN);
  for (long c = 0; c < count && c < CPU_SETSIZE; ++c)
    CPU_SET(int(c), &cores);
  pthread_setaffinity_np(pthread_self(), sizeof cores, &cores);
#endif
  std::unique_lock<std::mutex> hold(Lock);
  for (;;)
  {
    Changed.wait(hold, [this] { return Busy || Stop; });
    if (Stop)
      return;
    hold.unlock();
    std::exception_ptr failed;
    try
    {
      Job();
    }
    catch (...)
    {
      failed = std::current_exception();
    }
    hold.lock();
    Failed = failed;
    Busy = false;
    Changed.notify_all();
  }
}

bool IdleCoreWorker::KeptCoreFor(std::chrono::microseconds span)
{
  const auto start = std::chrono::steady_clock::now();
  auto last = start;
  for (;;)
  {
    const auto now = std::chrono::steady_clock::now();
    if (now - last > std::chrono::microseconds(500))
      return false;
    if (now - start >= span)
      return true;
    last = now;
  }
}

std::chrono::nanoseconds IdleCoreWorker::ThreadTime()
{
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return std::chrono::seconds(t.tv_sec) + std::chrono::nanoseconds(t.tv_nsec);
}

} // namespace raysuite::tv
