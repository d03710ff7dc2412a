// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "BoundaryTrees.h"
#include "GridBlock.h"

#include <cstdint>
#include <vector>

namespace raysuite::ctdi
{

/// What the distributed contour tree needs from the ranks (MPI through
/// VTK's controller in the filter, threads in the unit tests). Every call
/// is collective: all ranks make it, in the same order.
class BlockExchange
{
public:
  virtual ~BlockExchange() = default;
  /// True when every rank passes true (a rank that failed says so, and no
  /// rank goes on to wait for it).
  virtual bool AllSucceeded(bool mine) = 0;
  /// Every rank's block, by rank.
  virtual std::vector<GridBlock> AllBlocks(const GridBlock& mine) = 0;
  /// The boundary vertices of all other ranks.
  virtual std::vector<BoundaryVertex> OthersBoundaries(const std::vector<BoundaryVertex>& mine) = 0;
  /// Element-wise sum over the ranks, in place.
  virtual void Sum(std::vector<std::uint64_t>& values) = 0;
  virtual int Rank() const = 0;
};

/// What one rank held and moved, for the per-rank counters.
struct BlockCounters
{
  std::uint64_t Vertices = 0;         ///< of its block
  std::uint64_t BoundaryVertices = 0; ///< sent: its boundary trees' vertices
  std::uint64_t ReceivedVertices = 0; ///< the other ranks' boundary vertices
  std::uint64_t BytesMoved = 0;       ///< sent and received
};

} // namespace raysuite::ctdi
