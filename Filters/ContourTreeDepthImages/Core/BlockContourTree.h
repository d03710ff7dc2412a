// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "BoundaryTrees.h"
#include "ContourTree.h"

#include <cstdint>
#include <vector>

namespace raysuite::ctdi
{

/// Phase two of the distributed contour tree: the global contour tree as
/// one block sees it. The block's grid is glued to the other blocks'
/// boundary trees (their reduced join and split trees as extra edges), so
/// the join and split trees of that graph are the global ones restricted
/// to the block's vertices and every block's boundary vertices; merging
/// them (Carr, Snoeyink and Axen) gives the global contour tree restricted
/// to those vertices. It has every supernode (they are all boundary
/// vertices of some block), hence every superarc, numbered as one rank
/// numbers them; each of the block's vertices gets its superarc.
struct BlockContourTree
{
  /// Supernodes are global ids; VertexArc covers the block's vertices;
  /// Interior counts only the regular vertices `counted` marks (each shared
  /// vertex on one block), so summing it over the blocks gives one rank's.
  /// SupernodeValues gets the supernodes' values.
  static ContourTree Compute(const GridBlock& block, const VertexOrder& order, const BoundaryTrees::KeyOf& key,
    const BoundaryTrees::ValueOf& value, const std::vector<BoundaryVertex>& others,
    const std::vector<std::uint8_t>& counted, std::vector<double>& supernodeValues);
};

} // namespace raysuite::ctdi
