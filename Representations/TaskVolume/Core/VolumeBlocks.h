// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace raysuite::tv
{

/// A scalar volume on a regular grid (x fastest), as the renderer reads it:
/// the whole volume, or one rank's piece of it. Positions follow VTK's
/// extents: vertex (i, j, k) of the piece is global vertex Offset + (i, j, k)
/// at Origin + Spacing * (Offset + (i, j, k)), so every rank computes the
/// same coordinates for a shared face, bit for bit.
struct ScalarVolume
{
  std::array<std::int64_t, 3> Dims{ 0, 0, 0 };
  std::array<std::int64_t, 3> Offset{ 0, 0, 0 }; ///< global index of the first vertex
  std::array<double, 3> Origin{ 0, 0, 0 }, Spacing{ 1, 1, 1 };
  const float* Values = nullptr; ///< NaN = transparent
};

/// The volume cut into blocks of BlockSize^3 cells on the global grid
/// (block b covers global cells [b * BlockSize, (b + 1) * BlockSize); the
/// blocks at a piece's border are smaller). A block owns the space of its
/// cells; sampling inside it reads the vertices of those cells, i.e. one
/// layer beyond its own vertices (the ghost layer a distributed block
/// carries). Min/max per block let empty blocks be skipped against the
/// transfer function. An empty volume (a rank without data) has no blocks.
struct VolumeBlocks
{
  struct Block
  {
    std::array<std::int64_t, 3> Index;        ///< global block coordinates
    std::array<std::int64_t, 3> Cell0, Cell1; ///< the piece's cells [Cell0, Cell1)
    std::array<double, 3> Low, High;          ///< world box
    float Min, Max;                           ///< finite values of its vertices
    std::uint64_t NanVertices;
  };
  std::int64_t BlockSize = 1;
  std::array<std::int64_t, 3> Count{ 0, 0, 0 }; ///< of this piece
  std::vector<Block> Blocks;

  VolumeBlocks(const ScalarVolume& volume, std::int64_t blockSize);
  VolumeBlocks() = default; ///< filled by hand (BrickCache)
};

} // namespace raysuite::tv
