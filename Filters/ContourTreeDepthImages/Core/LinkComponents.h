// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "GridTopology.h"

#include <array>
#include <cstdint>

namespace raysuite::ctdi
{

/// Connected components of a vertex's link in the Freudenthal triangulation
/// for every subset of its 14 neighbours (a 14-bit mask): the mask of one
/// representative neighbour per component. A sweep then needs one
/// union-find lookup per component instead of one per neighbour, which is
/// what makes the merge trees fast: most vertices are regular (one upper
/// and one lower component).
class LinkComponents
{
public:
  static const LinkComponents& Freudenthal()
  {
    static const LinkComponents table;
    return table;
  }
  std::uint16_t Representatives(std::uint16_t mask) const { return Table[mask]; }

private:
  LinkComponents()
  {
    const GridTopology grid(3, 3, 3); // any grid: only the offsets are used
    constexpr int n = GridTopology::NeighborCount;
    std::array<std::uint16_t, n> adjacent{};
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        for (int c = 0; c < n; ++c)
        {
          const auto &oa = grid.Offset(a), &ob = grid.Offset(b), &oc = grid.Offset(c);
          if (a != b && ob[0] - oa[0] == oc[0] && ob[1] - oa[1] == oc[1] && ob[2] - oa[2] == oc[2])
            adjacent[a] |= std::uint16_t(1u << b);
        }
    for (unsigned mask = 0; mask < Table.size(); ++mask)
    {
      std::uint16_t left = std::uint16_t(mask), reps = 0;
      while (left)
      {
        const int first = __builtin_ctz(left);
        reps |= std::uint16_t(1u << first);
        std::uint16_t component = std::uint16_t(1u << first), grown;
        do
        {
          grown = component;
          for (int k = 0; k < n; ++k)
            if (component & (1u << k))
              grown |= adjacent[k] & mask;
          std::swap(grown, component);
        } while (grown != component);
        left &= std::uint16_t(~component);
      }
      Table[mask] = reps;
    }
  }
  std::array<std::uint16_t, 1u << GridTopology::NeighborCount> Table{};
};

} // namespace raysuite::ctdi
