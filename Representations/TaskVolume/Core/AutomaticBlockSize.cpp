// SPDX-License-Identifier: BSD-3-Clause
#include "AutomaticBlockSize.h"

#include <cstdint>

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

std::size_t AutomaticBlockSize(
  const std::vector<const VolumeBlocks*>& cuts, const TransferFunction& tf, const RankGroup* ranks)
{
  std::vector<std::uint64_t> cells(cuts.size());
  for (std::size_t c = 0; c < cuts.size(); ++c)
    cells[c] = NonEmptyCells(*cuts[c], tf);
  if (ranks && ranks->Size() > 1)
    MPI_Allreduce(
      MPI_IN_PLACE, cells.data(), int(cells.size()), MPI_UINT64_T, MPI_SUM, ranks->Comm());
  std::size_t chosen = 0;
  for (std::size_t c = 1; c < cuts.size(); ++c)
    if (4 * cells[c] <= 5 * cells[0])
      chosen = c;
  return chosen;
}

} // namespace raysuite::tv
