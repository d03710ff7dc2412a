// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace raysuite::fluid
{

/// Asks the kernel to back a large, not yet touched buffer with transparent
/// huge pages (Linux, where THP is in "madvise" mode). Filling hundreds of
/// megabytes of fresh output then takes 512 times fewer page faults, which
/// on virtual machines costs as much as the preprocessing itself. A hint
/// only: elsewhere, or when refused, nothing changes.
inline void AdviseHugePages(void* data, std::size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t Huge = std::uintptr_t(2) << 20;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(data) + Huge - 1) & ~(Huge - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(Huge - 1);
  if (end > begin)
  {
    madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  }
#else
  (void)data;
  (void)bytes;
#endif
}

/// std::allocator for large scratch arrays: buffers of 4 MiB and more are
/// 2 MiB aligned and advised to use huge pages before they are first touched.
template <typename T>
struct HugePageAllocator
{
  using value_type = T;
  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept
  {
  }
  T* allocate(std::size_t count)
  {
    constexpr std::size_t Huge = std::size_t(2) << 20;
    const std::size_t bytes = count * sizeof(T);
    void* p = nullptr;
    if (bytes >= 2 * Huge)
    {
      p = std::aligned_alloc(Huge, (bytes + Huge - 1) / Huge * Huge);
      if (p)
      {
        AdviseHugePages(p, bytes);
      }
    }
    if (!p)
    {
      p = std::malloc(bytes ? bytes : 1);
    }
    if (!p)
    {
      throw std::bad_alloc();
    }
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) noexcept { std::free(p); }
  template <typename U>
  bool operator==(const HugePageAllocator<U>&) const noexcept
  {
    return true;
  }
  template <typename U>
  bool operator!=(const HugePageAllocator<U>&) const noexcept
  {
    return false;
  }
};

/// A vector for per-particle scratch data.
template <typename T>
using LargeVector = std::vector<T, HugePageAllocator<T>>;

} // namespace raysuite::fluid
