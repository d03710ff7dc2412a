// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <vector>

namespace raysuite::ctdi
{

/// Finds the contour-tree arc of a point inside a cell (Weber et al. 2007,
/// thesis 4.5.1): a monotone path through the point joins a cell corner
/// above it to one below it; monotone paths in the domain are monotone paths
/// in the contour tree, so the point lies where that tree path passes its
/// value. The walk goes down superarcs from the upper corner's position,
/// choosing at each supernode the arc towards the lower corner (an
/// Euler-tour interval test on the rooted tree).
class MonotonePathLocator
{
public:
  /// Supernodes are indexed in increasing value order; superarc a joins
  /// low[a] < high[a].
  MonotonePathLocator(std::vector<double> supernodeValues, const std::vector<std::uint32_t>& low,
    const std::vector<std::uint32_t>& high);

  /// A position in the tree: a superarc, or Supernode | index.
  static constexpr std::uint32_t Supernode = 0x80000000u;

  /// The superarc (or Supernode | node) at value, on the tree path from
  /// upper down to lower (positions as ContourTree::VertexArc encodes them),
  /// with value(lower) <= value <= value(upper).
  std::uint32_t Locate(std::uint32_t upper, std::uint32_t lower, double value) const;

private:
  std::vector<double> Value;
  std::vector<std::uint32_t> Low, High;
  std::vector<std::uint32_t> DownOffsets, DownArcs; ///< arcs below each supernode
  std::vector<std::uint32_t> Parent, Enter, Leave;  ///< rooted at supernode 0

  bool InSubtree(std::uint32_t node, std::uint32_t root) const
  {
    return Enter[root] <= Enter[node] && Enter[node] < Leave[root];
  }
  /// Whether target lies beyond arc a when leaving node s through it.
  bool Towards(std::uint32_t s, std::uint32_t a, std::uint32_t target) const;
};

} // namespace raysuite::ctdi
