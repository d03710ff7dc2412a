// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "BoundaryTrees.h"
#include "ContourTree.h"

#include <cstdint>
#include <vector>

namespace raysuite::ctdi
{

/// Phase two of the distributed contour tree: the global contour tree as
/// one block sees it. Every block's boundary trees (reduced join and split
/// trees) glued at their shared vertices give the global join and split
/// trees restricted to the kept vertices; the block's own regular vertices
/// are then put back on them (Augment), which gives the global trees
/// restricted to the block's vertices and every kept vertex, and merging
/// those (Carr, Snoeyink and Axen) gives the global contour tree restricted
/// to the same vertices. It has every supernode (they are all boundary
/// vertices of some block), hence every superarc, numbered as one rank
/// numbers them; each of the block's vertices gets its superarc.
struct BlockContourTree
{
  /// Supernodes are global ids; VertexArc covers the block's vertices;
  /// Interior counts only the regular vertices `counted` marks (each shared
  /// vertex on one block), so summing it over the blocks gives one rank's.
  /// SupernodeValues gets the supernodes' values.
  /// `mine` is this block's phase one (its trees are reused); `order` is
  /// the block's vertex order (released once merged with the others').
  static ContourTree Compute(const GridBlock& block, VertexOrder&& order,
    const BoundaryTrees::KeyOf& key, const BoundaryTrees::ValueOf& value, BoundaryTrees&& mine,
    const std::vector<BoundaryVertex>& others, const std::vector<std::uint8_t>& counted,
    std::vector<double>& supernodeValues);
};

} // namespace raysuite::ctdi
