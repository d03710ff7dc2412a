// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace raysuite::tv
{

/// A scalar volume on a regular grid (x fastest), as the renderer reads it.
struct ScalarVolume
{
  std::array<std::int64_t, 3> Dims{ 0, 0, 0 };
  std::array<double, 3> Origin{ 0, 0, 0 }, Spacing{ 1, 1, 1 };
  const float* Values = nullptr; ///< NaN = transparent
};

/// The volume cut into blocks of BlockSize^3 cells (the last ones smaller).
/// A block owns the space of its cells; sampling inside it reads the
/// vertices of those cells, i.e. one layer beyond its own vertices (the
/// ghost layer a distributed block carries). Min/max per block let empty
/// blocks be skipped against the transfer function.
struct VolumeBlocks
{
  struct Block
  {
    std::array<std::int64_t, 3> Index;      ///< block coordinates
    std::array<std::int64_t, 3> Cell0, Cell1; ///< cells [Cell0, Cell1)
    std::array<double, 3> Low, High;          ///< world box
    float Min, Max;                            ///< finite values of its vertices
    std::uint64_t NanVertices;
  };
  std::array<std::int64_t, 3> Count{ 0, 0, 0 };
  std::vector<Block> Blocks;

  VolumeBlocks(const ScalarVolume& volume, std::int64_t blockSize);
};

} // namespace raysuite::tv
