// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "ContourTree.h"

#include <cstdint>
#include <vector>

namespace raysuite::ctdi
{

/// One branch: a monotone path of the contour tree from a saddle to an
/// extremum (the root branch runs from the global minimum to the global
/// maximum; its "saddle" is the minimum).
struct Branch
{
  std::uint32_t Saddle = 0, Extremum = 0; ///< supernode indices
  std::int64_t Parent = -1;               ///< branch id, -1 for the root
  double SaddleValue = 0, ExtremumValue = 0;
  double Persistence = 0;          ///< |ExtremumValue - SaddleValue|
  std::uint64_t Volume = 0;        ///< vertices of the branch itself
  std::uint64_t SubtreeVolume = 0; ///< with all its descendants
  std::int32_t Depth = 0;          ///< 0 for the root
  bool ExtremumIsMaximum = true;
};

/// Branch decomposition of a contour tree (Pascucci et al. 2004) by subtree
/// height, the rule of VTK-m's ComputeHeightBranchDecomposition: at every
/// supernode the branch continues towards the up and down neighbours whose
/// side of the tree spans the largest value range (ties: smaller minimum,
/// then larger maximum, by vertex order), so both give the same pairs.
struct BranchDecomposition
{
  /// Index = stable branch id: 0 is the root, then by decreasing
  /// persistence (ties: parents first, then by extremum).
  std::vector<Branch> Branches;
  std::vector<std::uint32_t> SupernodeBranch;
  std::vector<std::uint32_t> SuperarcBranch;

  static BranchDecomposition Compute(
    const ContourTree& tree, const std::vector<double>& supernodeValues);

  /// Branch of a vertex from its ContourTree::VertexArc entry.
  std::uint32_t BranchOf(std::uint32_t vertexArc) const
  {
    return (vertexArc & ContourTree::SupernodeFlag)
      ? SupernodeBranch[vertexArc & ~ContourTree::SupernodeFlag]
      : SuperarcBranch[vertexArc];
  }
};

} // namespace raysuite::ctdi
