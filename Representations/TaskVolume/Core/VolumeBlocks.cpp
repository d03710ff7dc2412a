// SPDX-License-Identifier: BSD-3-Clause
#include "VolumeBlocks.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace raysuite::tv
{

namespace
{
std::int64_t FloorDiv(std::int64_t a, std::int64_t b)
{
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}
}

VolumeBlocks::VolumeBlocks(const ScalarVolume& v, std::int64_t blockSize)
  : BlockSize(blockSize)
{
  if (blockSize < 1)
    throw std::invalid_argument("block size must be at least one cell");
  for (int a = 0; a < 3; ++a)
    if (!(v.Spacing[a] > 0) || !std::isfinite(v.Spacing[a]))
      throw std::invalid_argument("volume spacing must be positive and finite");
  if (v.Dims[0] == 0 || v.Dims[1] == 0 || v.Dims[2] == 0)
    return; // a piece without data
  if (!v.Values)
    throw std::invalid_argument("volume has no values");
  std::array<std::int64_t, 3> first{};
  for (int a = 0; a < 3; ++a)
  {
    if (v.Dims[a] < 1)
      throw std::invalid_argument("volume dimensions must be positive");
    // A flat axis (one vertex) has one cell of zero thickness.
    const std::int64_t cells = std::max<std::int64_t>(1, v.Dims[a] - 1);
    first[a] = FloorDiv(v.Offset[a], blockSize);
    Count[a] = FloorDiv(v.Offset[a] + cells - 1, blockSize) - first[a] + 1;
  }
  Blocks.resize(std::size_t(Count[0] * Count[1] * Count[2]));
  tbb::parallel_for(std::size_t(0), Blocks.size(),
    [&](std::size_t b)
    {
      Block& block = Blocks[b];
      const std::int64_t local[3] = { std::int64_t(b) % Count[0],
        (std::int64_t(b) / Count[0]) % Count[1], std::int64_t(b) / (Count[0] * Count[1]) };
      for (int a = 0; a < 3; ++a)
      {
        const std::int64_t cells = std::max<std::int64_t>(1, v.Dims[a] - 1);
        block.Index[a] = first[a] + local[a];
        block.Cell0[a] = std::max<std::int64_t>(0, block.Index[a] * blockSize - v.Offset[a]);
        block.Cell1[a] = std::min(cells, (block.Index[a] + 1) * blockSize - v.Offset[a]);
        // From global indices, so neighbouring pieces agree on shared faces.
        block.Low[a] = v.Origin[a] + v.Spacing[a] * double(v.Offset[a] + block.Cell0[a]);
        block.High[a] = v.Origin[a] +
          v.Spacing[a] * double(v.Offset[a] + std::min(block.Cell1[a], v.Dims[a] - 1));
      }
      float lo = std::numeric_limits<float>::infinity(), hi = -lo;
      std::uint64_t nan = 0;
      for (std::int64_t k = block.Cell0[2]; k <= std::min(block.Cell1[2], v.Dims[2] - 1); ++k)
        for (std::int64_t j = block.Cell0[1]; j <= std::min(block.Cell1[1], v.Dims[1] - 1); ++j)
          for (std::int64_t i = block.Cell0[0]; i <= std::min(block.Cell1[0], v.Dims[0] - 1); ++i)
          {
            const float x = v.Values[i + v.Dims[0] * (j + v.Dims[1] * k)];
            if (std::isnan(x))
              ++nan;
            else
            {
              lo = std::min(lo, x);
              hi = std::max(hi, x);
            }
          }
      block.Min = lo;
      block.Max = hi;
      block.NanVertices = nan;
    });
}

} // namespace raysuite::tv
