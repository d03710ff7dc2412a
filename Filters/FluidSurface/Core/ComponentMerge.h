// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cstdint>
#include <tuple>
#include <vector>

namespace raysuite::fluid
{

/// Where a particle comes in the order of one rank holding all particles:
/// its cell of the common grid, then its data (position, h, kind,
/// velocity), as the grid numbers the particles of a cell.
struct ParticleOrderKey
{
  std::uint64_t Cell = ~std::uint64_t(0);
  std::array<double, 8> Data{};

  bool operator<(const ParticleOrderKey& o) const
  {
    return std::tie(Cell, Data) < std::tie(o.Cell, o.Data);
  }
};

/// Joins the thick-boundary components a rank finds among its own and its
/// ghost particles with the other ranks' (thesis 3.4.2 connects particles
/// within r_cc h_i: a chain can leave a rank's piece and come back), so that
/// every rank labels every component as one rank holding all particles
/// would. The cores call it; the VTK layer implements it over MPI.
class ComponentMerge
{
public:
  virtual ~ComponentMerge() = default;

  /// label[i]: this rank's component of its input particle i (0 ... L-1),
  /// or -1 for particles outside the thick boundary or skipped; first[c]:
  /// the smallest order key among component c's own (not ghost) particles
  /// (the default key when it has none). Collective. Returns the global
  /// component of each input particle (-1 where label is -1), numbered in
  /// the order of each component's smallest key over all ranks, and sets
  /// count to the number of components over all ranks.
  virtual std::vector<std::int32_t> Merge(const std::vector<std::int32_t>& label,
    const std::vector<ParticleOrderKey>& first, std::size_t& count) const = 0;
};

} // namespace raysuite::fluid
