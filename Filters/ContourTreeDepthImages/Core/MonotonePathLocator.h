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
  /// with value(lower) <= value <= value(upper). (Walking up from the lower
  /// corner instead was measured 4x slower on the jet: its background
  /// plateau sits on one long chain of supernodes.)
  ///
  /// With regions (a segmentation's region per superarc and per supernode,
  /// e.g. simplified branches), the walk stops as soon as it reaches the
  /// lower corner's region and returns lower: the rest of the path stays in
  /// that connected region.
  std::uint32_t Locate(std::uint32_t upper, std::uint32_t lower, double value,
    const std::uint32_t* arcRegion = nullptr, const std::uint32_t* nodeRegion = nullptr,
    std::uint32_t lowerRegion = UINT32_MAX) const;

private:
  std::vector<double> Value;
  std::vector<std::uint32_t> Low, High;
  /// The tree rooted at supernode 0: Euler-tour intervals, the arc to the
  /// parent, children in tour order (so the one towards a node is found by
  /// binary search).
  std::vector<std::uint32_t> Parent, ParentArc, Enter, Leave, ChildOffsets, Children;

  bool InSubtree(std::uint32_t node, std::uint32_t root) const
  {
    return Enter[root] <= Enter[node] && Enter[node] < Leave[root];
  }
  /// The arc leaving node s towards target (a node), or UINT32_MAX if target is s.
  std::uint32_t Towards(std::uint32_t s, std::uint32_t target) const;
};

} // namespace raysuite::ctdi
