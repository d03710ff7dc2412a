// SPDX-License-Identifier: BSD-3-Clause
#include "Hdf5Lock.h"

#include <mutex>

namespace raysuite::hdf5
{
namespace
{
std::recursive_mutex& ProcessLock()
{
  static std::recursive_mutex lock;
  return lock;
}

/// How many Hdf5Locks the calling thread holds (the lock is recursive).
thread_local int HeldCount = 0;
} // namespace

Hdf5Lock::Hdf5Lock()
{
  ProcessLock().lock();
  ++HeldCount;
}

Hdf5Lock::~Hdf5Lock()
{
  --HeldCount;
  ProcessLock().unlock();
}

bool Hdf5Lock::HeldByThisThread() noexcept
{
  return HeldCount > 0;
}

} // namespace raysuite::hdf5
