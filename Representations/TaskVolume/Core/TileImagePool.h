// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "TileImage.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/spin_mutex.h>

#include <cstddef>
#include <memory>
#include <vector>

namespace raysuite::tv
{

/// Tile images to reuse within a frame and from frame to frame: a new one
/// faults in its pages, which costs more than the blending (about 10 us a
/// page on these machines).
///
/// Each thread keeps a few images of its own (warm in its cache, no lock);
/// what it gives back beyond that goes to one shared list, where any thread
/// takes from. Per-thread lists alone would let images drift: over ranks,
/// the idle-core helper takes images that the rank's main thread gives back
/// after compositing, so the helper allocated new ones every frame while
/// the main thread's list grew without bound (2,650 page faults a frame).
class TileImagePool
{
public:
  /// An image with room for `pixels` (allocated only when the pool is empty).
  std::unique_ptr<TileImage> Take(std::size_t pixels);
  void Give(std::unique_ptr<TileImage> image);

  /// Images held now, in all lists; and images made since the pool was
  /// (not taken from it). Both only while no thread takes or gives.
  std::size_t Size() const;
  std::size_t Made() const { return Allocated; }

  /// Images a thread keeps without the lock.
  static constexpr std::size_t LocalCapacity = 8;

private:
  tbb::enumerable_thread_specific<std::vector<std::unique_ptr<TileImage>>> Local;
  mutable tbb::spin_mutex Lock;
  std::vector<std::unique_ptr<TileImage>> Shared; ///< under Lock
  std::size_t Allocated = 0;                      ///< under Lock
};

} // namespace raysuite::tv
