// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "GridBlock.h"
#include "GridTopology.h"
#include "MergeTree.h"
#include "VertexOrder.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace raysuite::ctdi
{

/// One vertex of a block's boundary trees, as the ranks exchange it:
/// its global id, its place in the global vertex order (Key, then Id), its
/// value, and its neighbour towards the root in the block's join and split
/// trees reduced to these vertices (global ids, NoVertex at a root).
struct BoundaryVertex
{
  std::uint64_t Key = 0; ///< order-preserving bits of the value
  std::uint32_t Id = 0, JoinNext = 0, SplitNext = 0;
  double Value = 0;

  bool operator<(const BoundaryVertex& o) const
  {
    return Key < o.Key || (Key == o.Key && Id < o.Id);
  }
};

/// Phase one of the distributed contour tree: a block's join and split
/// trees reduced to the vertices the other blocks need, namely those it
/// shares with another block or on faces another block continues, plus
/// the block's own critical vertices
/// (every critical vertex of the whole field is one of these). Between two
/// of them the reduced tree keeps exactly the superlevel (sublevel)
/// connectivity the block gives, which is what gluing the blocks needs
/// (Morozov and Weber's distributed merge trees reduce to boundaries too).
struct BoundaryTrees
{
  using KeyOf = std::function<std::uint64_t(std::uint32_t local)>;
  using ValueOf = std::function<double(std::uint32_t local)>;

  /// What the other ranks get: the kept vertices with their reduced trees.
  std::vector<BoundaryVertex> Vertices;
  /// What this rank keeps for phase two: its augmented trees and which of
  /// its vertices are kept (Vertices in local index order).
  MergeTree Join, Split;
  std::vector<std::uint8_t> Kept;

  /// The vertices this block shares with `otherBlocks` are kept, so that
  /// blocks agree on what they keep where they overlap (one shared layer,
  /// or more with ghost levels).
  static BoundaryTrees Compute(const GridBlock& block, const GridTopology& grid,
    const VertexOrder& order, const KeyOf& key, const ValueOf& value,
    const std::vector<GridBlock>& otherBlocks = {});
};

} // namespace raysuite::ctdi
