// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "RankReduction.h"

#include <array>
#include <cstddef>
#include <vector>

namespace raysuite::fluid
{

/// Disjoint axis-aligned boxes, one per domain, that tile a common box: a
/// k-d split of the points of every rank, each cut at the weighted median
/// that gives both halves their share of the domains. The medians come from
/// histograms summed over the ranks, so no rank sees another's points and
/// every rank builds the same boxes (sort-last rendering: domain r is what
/// rank r ray casts, disjoint boxes composite by depth without seams). Each
/// cut is on the axis that moves the fewest points from the rank that holds
/// them to the rank whose domain they fall in: data already split in space
/// (slabs, blocks) keeps its split.
class SpatialPartition
{
public:
  using Box = std::array<double, 6>; ///< xmin xmax ymin ymax zmin zmax

  /// Collective over ranks (every rank passes the same bounds and domain
  /// count). xyz holds count points of this rank; bounds is the box the
  /// domains tile. Histograms of `bins` bins place each cut.
  static SpatialPartition Build(const double* xyz, std::size_t count, const Box& bounds,
    int domains, const RankReduction& ranks, int bins = 1024);

  int GetNumberOfDomains() const { return int(this->Boxes.size()); }
  const Box& GetBox(int domain) const { return this->Boxes[std::size_t(domain)]; }

  /// Calls f(domain) for each domain whose box overlaps [lo, hi] (closed).
  template <typename F>
  void ForEachOverlapping(const double lo[3], const double hi[3], F f) const
  {
    for (std::size_t d = 0; d < this->Boxes.size(); ++d)
    {
      const Box& b = this->Boxes[d];
      if (lo[0] <= b[1] && hi[0] >= b[0] && lo[1] <= b[3] && hi[1] >= b[2] && lo[2] <= b[5] &&
        hi[2] >= b[4])
      {
        f(int(d));
      }
    }
  }

  /// The ray o + t d, t in [t0, t1], clipped to box: false when it misses.
  static bool Clip(const Box& box, const double o[3], const double d[3], double& t0, double& t1);

private:
  std::vector<Box> Boxes;
};

} // namespace raysuite::fluid
