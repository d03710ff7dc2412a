// SPDX-License-Identifier: BSD-3-Clause
#include "AutomaticBlockSize.h"

namespace raysuite::tv
{
namespace
{

/// Cells of the blocks that are not fully transparent (nor all NaN).
std::uint64_t NonEmptyCells(const VolumeBlocks& blocks, const TransferFunction& tf)
{
  std::uint64_t cells = 0;
  for (const VolumeBlocks::Block& b : blocks.Blocks)
    if (b.Min <= b.Max && !tf.Transparent(b.Min, b.Max))
      cells += std::uint64_t(b.Cell1[0] - b.Cell0[0]) * std::uint64_t(b.Cell1[1] - b.Cell0[1]) *
        std::uint64_t(b.Cell1[2] - b.Cell0[2]);
  return cells;
}

} // namespace

std::int64_t AutomaticBlockSize(
  const VolumeBlocks& small, const VolumeBlocks& large, const TransferFunction& tf, const RankGroup* ranks)
{
  std::uint64_t cells[2] = { NonEmptyCells(small, tf), NonEmptyCells(large, tf) };
  if (ranks && ranks->Size() > 1)
    MPI_Allreduce(MPI_IN_PLACE, cells, 2, MPI_UINT64_T, MPI_SUM, ranks->Comm());
  return 4 * cells[1] <= 5 * cells[0] ? large.BlockSize : small.BlockSize;
}

} // namespace raysuite::tv
