// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "MergeTree.h"

#include <cstdint>
#include <vector>

namespace raysuite::ctdi
{

/// The contour tree of a grid field: its critical vertices (supernodes),
/// the arcs between them (superarcs) and, for every vertex, the superarc it
/// lies on. Built by merging the join and split trees (Carr, Snoeyink and
/// Axen 2003) and collapsing the regular vertices.
struct ContourTree
{
  struct Superarc
  {
    std::uint32_t Low, High; ///< supernode indices, Low < High (by value)
    std::uint32_t Interior;  ///< regular vertices on the arc
  };

  /// Critical vertices in increasing order (by value, ties by index), so a
  /// supernode index compares like the vertex order.
  std::vector<std::uint32_t> Supernodes;
  std::vector<Superarc> Superarcs;
  /// Per vertex: its superarc, or SupernodeFlag | supernode index.
  std::vector<std::uint32_t> VertexArc;
  static constexpr std::uint32_t SupernodeFlag = 0x80000000u;

  /// Join and split trees are computed in parallel, then merged.
  static ContourTree Compute(const GridTopology& grid, const VertexOrder& order);

  /// Merges an augmented join and split tree; Arcs[v] is v's neighbour in
  /// the contour tree towards the vertex pruned last (NoVertex there).
  static std::vector<std::uint32_t> Merge(MergeTree&& join, MergeTree&& split);

  /// Collapses the augmented contour tree to supernodes and superarcs.
  static ContourTree Reduce(const std::vector<std::uint32_t>& arcs, const VertexOrder& order);

  /// Numbers the superarcs by their ends (Low, then High) and renames them
  /// in VertexArc, so every rank and one rank number them alike.
  void NumberSuperarcs();
};

} // namespace raysuite::ctdi
