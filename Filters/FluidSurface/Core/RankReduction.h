// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace raysuite::fluid
{

/// The collective operations the cores need when data or work is split over
/// ranks. The VTK layer implements it with vtkMultiProcessController; the
/// default one is a single process, so the cores stay usable in situ
/// without MPI. Every rank must make the same calls in the same order.
class RankReduction
{
public:
  virtual ~RankReduction() = default;

  virtual int GetRank() const { return 0; }
  virtual int GetNumberOfRanks() const { return 1; }

  /// Element-wise sum over all ranks, in place.
  virtual void Sum(std::vector<std::uint64_t>& values) const { (void)values; }
  virtual double Max(double value) const { return value; }
  virtual double Min(double value) const { return value; }

  /// Element-wise logical or of `count` flags over all ranks, in place.
  virtual void Or(std::uint8_t* flags, std::size_t count) const
  {
    (void)flags;
    (void)count;
  }

  /// Rank r has filled values[offsets[r], offsets[r + 1]) (offsets has
  /// GetNumberOfRanks() + 1 entries); afterwards every rank holds all blocks.
  virtual void AllGatherBlocks(double* values, const std::vector<std::size_t>& offsets) const
  {
    (void)values;
    (void)offsets;
  }

  /// Every rank's `mine` (the same size on every rank), rank after rank.
  virtual std::vector<std::uint32_t> AllGather(const std::vector<std::uint32_t>& mine) const
  {
    return mine;
  }

  /// The even split of `count` items over the ranks: rank r owns
  /// [offsets[r], offsets[r + 1]).
  std::vector<std::size_t> Shares(std::size_t count) const
  {
    const std::size_t ranks = std::size_t(this->GetNumberOfRanks());
    std::vector<std::size_t> offsets(ranks + 1);
    for (std::size_t r = 0; r <= ranks; ++r)
    {
      offsets[r] = count * r / ranks;
    }
    return offsets;
  }
};

} // namespace raysuite::fluid
