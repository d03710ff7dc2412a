// SPDX-License-Identifier: BSD-3-Clause
#include "VolumeBlocks.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace raysuite::tv
{

VolumeBlocks::VolumeBlocks(const ScalarVolume& v, std::int64_t blockSize)
{
  if (blockSize < 1)
    throw std::invalid_argument("block size must be at least one cell");
  if (!v.Values)
    throw std::invalid_argument("volume has no values");
  for (int a = 0; a < 3; ++a)
  {
    if (v.Dims[a] < 1)
      throw std::invalid_argument("volume dimensions must be positive");
    if (!(v.Spacing[a] > 0) || !std::isfinite(v.Spacing[a]))
      throw std::invalid_argument("volume spacing must be positive and finite");
    // A flat axis (one vertex) has one cell of zero thickness.
    const std::int64_t cells = std::max<std::int64_t>(1, v.Dims[a] - 1);
    Count[a] = (cells + blockSize - 1) / blockSize;
  }
  Blocks.resize(std::size_t(Count[0] * Count[1] * Count[2]));
  tbb::parallel_for(std::size_t(0), Blocks.size(), [&](std::size_t b) {
    Block& block = Blocks[b];
    block.Index = { std::int64_t(b) % Count[0], (std::int64_t(b) / Count[0]) % Count[1],
      std::int64_t(b) / (Count[0] * Count[1]) };
    for (int a = 0; a < 3; ++a)
    {
      const std::int64_t cells = std::max<std::int64_t>(1, v.Dims[a] - 1);
      block.Cell0[a] = block.Index[a] * blockSize;
      block.Cell1[a] = std::min(cells, block.Cell0[a] + blockSize);
      block.Low[a] = v.Origin[a] + v.Spacing[a] * double(block.Cell0[a]);
      block.High[a] = v.Origin[a] + v.Spacing[a] * double(std::min(block.Cell1[a], v.Dims[a] - 1));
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
