// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "GridTopology.h"
#include "VertexOrder.h"

#include <cstdint>
#include <vector>

namespace raysuite::ctdi
{

constexpr std::uint32_t NoVertex = UINT32_MAX;

/// The augmented join tree (sweep from the top: components of superlevel
/// sets merging) or split tree (sweep from the bottom) of a grid field,
/// Carr, Snoeyink and Axen 2003. Every vertex is a node; Next is its one
/// neighbour towards the root (below in the join tree, above in the split
/// tree), Children how many neighbours it has on the other side.
struct MergeTree
{
  enum class Kind
  {
    Join,
    Split
  };

  std::vector<std::uint32_t> Next;    ///< NoVertex at the root
  std::vector<std::uint8_t> Children; ///< at most 14: one per neighbour

  static MergeTree Compute(Kind kind, const GridTopology& grid, const VertexOrder& order);

  /// Edges besides the grid's, in compressed rows: vertex v's extra
  /// neighbours are Targets[Offsets[v] .. Offsets[v + 1]).
  struct Adjacency
  {
    std::vector<std::uint32_t> Offsets, Targets;
  };
  /// The tree of a graph: the first grid->VertexCount() vertices of the
  /// order are the grid's (none without a grid), all of them may have
  /// extra edges (a block glued to the other blocks' boundary trees).
  static MergeTree Compute(
    Kind kind, const GridTopology* grid, const VertexOrder& order, const Adjacency& extra);
};

} // namespace raysuite::ctdi
