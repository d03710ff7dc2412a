// SPDX-License-Identifier: BSD-3-Clause
#include "MacroCells.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace raysuite::tv
{

MacroCells::MacroCells(const ScalarVolume& v, std::int64_t size)
  : Size(size)
  , Dims(v.Dims)
{
  if (size < 1)
    throw std::invalid_argument("macro cells must be at least one cell");
  if (v.Dims[0] < 1 || v.Dims[1] < 1 || v.Dims[2] < 1)
    return; // a piece without data
  if (!v.Values)
    throw std::invalid_argument("volume has no values");
  std::array<std::int64_t, 3> cells{};
  for (int a = 0; a < 3; ++a)
  {
    cells[a] = std::max<std::int64_t>(1, v.Dims[a] - 1);
    Count[a] = (cells[a] + size - 1) / size;
  }
  const std::size_t n = std::size_t(Count[0] * Count[1] * Count[2]);
  Min.assign(n, std::numeric_limits<float>::infinity());
  Max.assign(n, -std::numeric_limits<float>::infinity());
  const std::int64_t nx = v.Dims[0], ny = v.Dims[1];
  // One z layer of macro cells per task: the row extrema of each vertex row
  // it reaches, x segment by x segment.
  tbb::parallel_for(std::int64_t(0), Count[2],
    [&](std::int64_t mk)
    {
      std::vector<float> rowMin(static_cast<std::size_t>(Count[0])),
        rowMax(static_cast<std::size_t>(Count[0]));
      const std::int64_t k0 = std::max<std::int64_t>(0, mk * size - 1),
                         k1 = std::min(v.Dims[2] - 1, (mk + 1) * size + 1);
      for (std::int64_t mj = 0; mj < Count[1]; ++mj)
      {
        const std::int64_t j0 = std::max<std::int64_t>(0, mj * size - 1),
                           j1 = std::min(ny - 1, (mj + 1) * size + 1);
        std::fill(rowMin.begin(), rowMin.end(), std::numeric_limits<float>::infinity());
        std::fill(rowMax.begin(), rowMax.end(), -std::numeric_limits<float>::infinity());
        for (std::int64_t k = k0; k <= k1; ++k)
          for (std::int64_t j = j0; j <= j1; ++j)
          {
            const float* row = v.Values + nx * (j + ny * k);
            for (std::int64_t mi = 0; mi < Count[0]; ++mi)
            {
              const std::int64_t i0 = std::max<std::int64_t>(0, mi * size - 1),
                                 i1 = std::min(nx - 1, (mi + 1) * size + 1);
              float lo = rowMin[std::size_t(mi)], hi = rowMax[std::size_t(mi)];
              for (std::int64_t i = i0; i <= i1; ++i)
              {
                const float x = row[i];
                // NaN compares false: it changes neither.
                lo = x < lo ? x : lo;
                hi = x > hi ? x : hi;
              }
              rowMin[std::size_t(mi)] = lo, rowMax[std::size_t(mi)] = hi;
            }
          }
        for (std::int64_t mi = 0; mi < Count[0]; ++mi)
        {
          Min[Index(mi, mj, mk)] = rowMin[std::size_t(mi)];
          Max[Index(mi, mj, mk)] = rowMax[std::size_t(mi)];
        }
      }
    });
}

std::vector<std::uint8_t> MacroCells::Transparent(const TransferFunction& tf) const
{
  // Entries with opacity up to each index, so a range is one subtraction.
  const int size = tf.GetSize();
  std::vector<int> opaque(std::size_t(size) + 1, 0);
  for (int i = 0; i < size; ++i)
    opaque[std::size_t(i) + 1] = opaque[std::size_t(i)] + (tf.Opacity(i) > 0 ? 1 : 0);
  std::vector<std::uint8_t> out(Min.size());
  tbb::parallel_for(std::size_t(0), Min.size(),
    [&](std::size_t m)
    {
      if (!(Min[m] <= Max[m]))
      {
        out[m] = 1; // NaN only: every sample is NaN, transparent
        return;
      }
      const int i0 = std::max(0, tf.Index(Min[m]) - 1),
                i1 = std::min(size - 1, tf.Index(Max[m]) + 1);
      out[m] = opaque[std::size_t(i1) + 1] - opaque[std::size_t(i0)] == 0 ? 1 : 0;
    });
  return out;
}

bool MacroCells::VisibleCells(const std::vector<std::uint8_t>& transparent,
  const std::array<std::int64_t, 3>& cell0, const std::array<std::int64_t, 3>& cell1,
  std::array<std::int64_t, 3>& low, std::array<std::int64_t, 3>& high) const
{
  std::int64_t m0[3], m1[3], lo[3], hi[3];
  for (int d = 0; d < 3; ++d)
  {
    m0[d] = cell0[d] / Size, m1[d] = (std::max(cell1[d], cell0[d] + 1) - 1) / Size;
    lo[d] = m1[d] + 1, hi[d] = m0[d] - 1;
  }
  for (std::int64_t k = m0[2]; k <= m1[2]; ++k)
    for (std::int64_t j = m0[1]; j <= m1[1]; ++j)
      for (std::int64_t i = m0[0]; i <= m1[0]; ++i)
        if (!transparent[Index(i, j, k)])
        {
          const std::int64_t m[3] = { i, j, k };
          for (int d = 0; d < 3; ++d)
            lo[d] = std::min(lo[d], m[d]), hi[d] = std::max(hi[d], m[d]);
        }
  if (lo[0] > hi[0])
    return false;
  for (int d = 0; d < 3; ++d)
  {
    low[d] = std::max(cell0[d], lo[d] * Size);
    high[d] = std::min(cell1[d], (hi[d] + 1) * Size);
  }
  return true;
}

} // namespace raysuite::tv
