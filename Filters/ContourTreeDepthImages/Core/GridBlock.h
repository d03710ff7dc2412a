// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace raysuite::ctdi
{

/// One rank's block of a grid: a box of vertices of the whole grid. A
/// vertex's global id is its index in the whole grid (x fastest), the id
/// one rank would give it; local indices run the same way over the block,
/// so local and global index order agree and ties break alike.
/// Neighbouring blocks share at least their boundary layer of vertices (as
/// ParaView's image pieces do), so every cell lies in some block.
struct GridBlock
{
  std::array<std::int64_t, 3> Whole{ 0, 0, 0 };  ///< whole grid, vertices per axis
  std::array<std::int64_t, 3> Offset{ 0, 0, 0 }; ///< first vertex of the block
  std::array<std::int64_t, 3> Dims{ 0, 0, 0 };   ///< vertices per axis, 0 when empty

  /// From point extents [x0, x1, y0, y1, z0, z1] (an empty one has x1 < x0).
  static GridBlock FromExtents(const int whole[6], const int piece[6])
  {
    GridBlock b;
    bool empty = false;
    for (int a = 0; a < 3; ++a)
    {
      b.Whole[a] = std::int64_t(whole[2 * a + 1]) - whole[2 * a] + 1;
      b.Offset[a] = std::int64_t(piece[2 * a]) - whole[2 * a];
      b.Dims[a] = std::int64_t(piece[2 * a + 1]) - piece[2 * a] + 1;
      empty = empty || b.Dims[a] <= 0;
      if (b.Dims[a] > 0 && (b.Offset[a] < 0 || b.Offset[a] + b.Dims[a] > b.Whole[a]))
        throw std::invalid_argument("a piece reaches outside the whole extent");
    }
    if (empty)
      b.Dims = { 0, 0, 0 };
    return b;
  }

  std::int64_t VertexCount() const { return Dims[0] * Dims[1] * Dims[2]; }
  bool Empty() const { return VertexCount() == 0; }

  std::uint32_t GlobalId(std::uint32_t local) const
  {
    const std::int64_t x = local % Dims[0], r = local / Dims[0], y = r % Dims[1], z = r / Dims[1];
    return std::uint32_t(x + Offset[0] + Whole[0] * (y + Offset[1] + Whole[1] * (z + Offset[2])));
  }
  /// The local index of a global id, or -1 when the block does not hold it.
  std::int64_t LocalIndex(std::uint32_t global) const
  {
    std::int64_t c[3] = { global % Whole[0], (global / Whole[0]) % Whole[1],
      global / (Whole[0] * Whole[1]) };
    for (int a = 0; a < 3; ++a)
    {
      c[a] -= Offset[a];
      if (c[a] < 0 || c[a] >= Dims[a])
        return -1;
    }
    return c[0] + Dims[0] * (c[1] + Dims[1] * c[2]);
  }

  /// Whether a local vertex lies on a face that another block continues,
  /// i.e. a face of the block inside the whole grid: every path of the
  /// triangulation out of the block leaves through such a vertex.
  bool OnInnerFace(std::uint32_t local) const
  {
    const std::int64_t c[3] = { local % Dims[0], (local / Dims[0]) % Dims[1],
      local / (Dims[0] * Dims[1]) };
    for (int a = 0; a < 3; ++a)
      if ((c[a] == 0 && Offset[a] > 0) || (c[a] == Dims[a] - 1 && Offset[a] + Dims[a] < Whole[a]))
        return true;
    return false;
  }

  /// Marks (1) the local vertices that `other` holds too: where blocks
  /// overlap (a shared layer, or more with ghost levels) both keep them.
  void MarkShared(const GridBlock& other, std::vector<std::uint8_t>& mine) const
  {
    ForEachShared(other, [&](std::size_t v) { mine[v] = 1; });
  }

  /// Marks (0) the local vertices that `other` holds too, e.g. to count each
  /// shared vertex on one block only.
  void ClearShared(const GridBlock& other, std::vector<std::uint8_t>& mine) const
  {
    ForEachShared(other, [&](std::size_t v) { mine[v] = 0; });
  }

  /// Calls f(local index) for every local vertex `other` holds too.
  template <typename F>
  void ForEachShared(const GridBlock& other, F&& f) const
  {
    if (Empty() || other.Empty())
      return;
    std::int64_t lo[3], hi[3];
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = std::max(Offset[a], other.Offset[a]) - Offset[a];
      hi[a] = std::min(Offset[a] + Dims[a], other.Offset[a] + other.Dims[a]) - Offset[a];
      if (hi[a] <= lo[a])
        return;
    }
    for (std::int64_t z = lo[2]; z < hi[2]; ++z)
      for (std::int64_t y = lo[1]; y < hi[1]; ++y)
        for (std::int64_t x = lo[0]; x < hi[0]; ++x)
          f(std::size_t(x + Dims[0] * (y + Dims[1] * z)));
  }
};

} // namespace raysuite::ctdi
