// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "FrontOpacity.h"
#include "TileImage.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace raysuite::tv
{

/// One tile's compositing (thesis 5.3.2): the visible blocks in visibility
/// order (front first, over all ranks) and a binary tree over them. At level
/// L node i covers positions [i 2^L, (i + 1) 2^L); its front input is the
/// result at position 2i 2^L, its back input the one at (2i + 1) 2^L, and
/// the back is blended behind the front where the front lives. Every rank
/// builds the same tree on its own, so nobody coordinates: the block behind
/// (the initiator) sends its result to the front one's rank (the receiver)
/// as soon as it is complete, saying which step of the receiver it is
/// (sender-initiated, thesis 5.3.3). No barrier between levels: each node
/// composites when its second input arrives, in whatever thread or order.
///
/// Opacity culling: once the front part [0, c) of the tile is opaque,
/// positions from c on are cancelled (Cancelled), and a node whose front
/// covers that part no longer waits for its back input: it goes on, and the
/// back input is dropped whenever it comes. Pixel culling: each complete
/// front part's opacity is published (FrontFor), so the render tasks behind
/// it stop their rays where the pixel is opaque already.
class TileCompositingTree
{
public:
  /// What the tree asks of its rank.
  struct Handlers
  {
    /// Blend behind (front over back) into front; both non-empty.
    std::function<void(TileImage& front, const TileImage& back, std::uint32_t backBlock)> Composite;
    /// The subtree result at position, done at this level, goes to the
    /// front input's rank (another one).
    std::function<void(std::size_t level, std::size_t position)> Send;
    /// The tile's image is complete (at position 0, on this rank).
    std::function<void()> Complete;
    /// Positions from covered on are hidden: tell their other ranks.
    std::function<void(std::size_t covered)> Cancel;
    /// An image the tree is done with (for reuse); null: freed.
    std::function<void(std::unique_ptr<TileImage>)> Release;
  };

  int X0 = 0, Y0 = 0, Width = 0, Height = 0;
  std::vector<std::uint32_t> Blocks; ///< global block ids, front first
  std::vector<int> Owner;            ///< rank per position
  std::vector<std::unique_ptr<TileImage>>
    Images; ///< per position: its leaf, then the subtrees it received
  std::vector<std::uint8_t>
    Empty; ///< per position: nothing to composite (cancelled or transparent)
  std::atomic<std::size_t> Cancelled{ SIZE_MAX };

  /// After Blocks and Owner are set.
  void Build();
  std::size_t Size() const { return Blocks.size(); }

  /// The subtree result of node (level, index) is in Images / Empty at its
  /// first position: climb. rank: this rank.
  void Arrive(std::size_t level, std::size_t index, int rank, const Handlers& handlers,
    bool culling, float cullingOpacity);

  /// The opacity of the largest complete front part before position, or
  /// null (none yet, or culling off). Safe while the tree is climbing.
  std::shared_ptr<const FrontOpacity> FrontFor(std::size_t position) const
  {
    std::shared_ptr<const FrontOpacity> f = std::atomic_load(&Front);
    return f && f->End <= position ? f : nullptr;
  }

  /// Lower Cancelled to covered (from another rank or this one).
  void CancelFrom(std::size_t covered);

  /// Messages this rank receives for this tile: one per node whose front
  /// input is here and back input elsewhere.
  std::size_t ExpectedMessages(int rank) const;

private:
  void Drop(std::size_t position, const Handlers& h);
  void Publish(std::size_t end);

  std::shared_ptr<const FrontOpacity> Front; ///< atomic_load / atomic_store only

  std::unique_ptr<std::atomic<int>[]> Arrivals; ///< per node (level, index)
  std::vector<std::size_t> LevelOffset;
};

} // namespace raysuite::tv
