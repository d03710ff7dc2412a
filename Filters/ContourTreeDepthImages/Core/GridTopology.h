// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>

namespace raysuite::ctdi
{

/// Vertices of a regular grid (x fastest, then y, then z) and their
/// neighbours in the Freudenthal triangulation: every cube is split into six
/// tetrahedra around its (1,1,1) diagonal, so a vertex has 14 neighbours, the
/// offsets in {0,1}^3 \ 0 and their negatives. The set is symmetric under
/// permuting the axes, so it is the triangulation VTK-m's contour tree uses.
class GridTopology
{
public:
  static constexpr int NeighborCount = 14;

  GridTopology(std::int64_t nx, std::int64_t ny, std::int64_t nz)
    : Dims{ nx, ny, nz }
  {
    if (nx < 1 || ny < 1 || nz < 1)
      throw std::invalid_argument("grid dimensions must be positive");
    if (nx * ny * nz > std::int64_t(UINT32_MAX) - 1)
      throw std::invalid_argument("grid has more than 2^32 - 2 vertices");
    int k = 0;
    for (int s : { 1, -1 })
      for (int dz = 0; dz <= 1; ++dz)
        for (int dy = 0; dy <= 1; ++dy)
          for (int dx = 0; dx <= 1; ++dx)
            if (dx | dy | dz)
            {
              Offsets[k] = { s * dx, s * dy, s * dz };
              Linear[k] = s * (dx + nx * (dy + ny * dz));
              ++k;
            }
  }

  std::int64_t VertexCount() const { return Dims[0] * Dims[1] * Dims[2]; }
  const std::array<std::int64_t, 3>& Dimensions() const { return Dims; }

  std::uint32_t Index(std::int64_t x, std::int64_t y, std::int64_t z) const
  {
    return std::uint32_t(x + Dims[0] * (y + Dims[1] * z));
  }
  void Coordinates(std::uint32_t v, std::int64_t& x, std::int64_t& y, std::int64_t& z) const
  {
    x = v % Dims[0];
    const std::int64_t r = v / Dims[0];
    y = r % Dims[1];
    z = r / Dims[1];
  }

  /// Calls f(u) for every Freudenthal neighbour u of vertex v.
  template <typename F>
  void ForEachNeighbor(std::uint32_t v, F&& f) const
  {
    ForEachIndexedNeighbor(v, [&f](int, std::uint32_t u) { f(u); });
  }

  /// Calls f(k, u) for every neighbour u, k its offset's index (0..13).
  template <typename F>
  void ForEachIndexedNeighbor(std::uint32_t v, F&& f) const
  {
    std::int64_t x, y, z;
    Coordinates(v, x, y, z);
    if (x > 0 && y > 0 && z > 0 && x + 1 < Dims[0] && y + 1 < Dims[1] && z + 1 < Dims[2])
    {
      for (int k = 0; k < NeighborCount; ++k)
        f(k, std::uint32_t(std::int64_t(v) + Linear[k]));
      return;
    }
    for (int k = 0; k < NeighborCount; ++k)
    {
      const std::int64_t ux = x + Offsets[k][0], uy = y + Offsets[k][1], uz = z + Offsets[k][2];
      if (ux >= 0 && uy >= 0 && uz >= 0 && ux < Dims[0] && uy < Dims[1] && uz < Dims[2])
        f(k, std::uint32_t(std::int64_t(v) + Linear[k]));
    }
  }

  const std::array<int, 3>& Offset(int k) const { return Offsets[k]; }

private:
  std::array<std::int64_t, 3> Dims;
  std::array<std::array<int, 3>, NeighborCount> Offsets{};
  std::array<std::int64_t, NeighborCount> Linear{};
};

} // namespace raysuite::ctdi
