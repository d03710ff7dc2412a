// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "RankReduction.h"

#include <cstdint>
#include <vector>

namespace raysuite::fluid
{

/// Exact order statistics of values spread over ranks, without gathering
/// them: a bisection over the bit patterns of doubles, one collective sum
/// per step (64 at most). The answer does not depend on how the values are
/// split, so 1 rank and N ranks agree to the bit.
class OrderStatistics
{
public:
  /// `local` is sorted in place. Returns the k-th smallest (0-based) of the
  /// union of all ranks' values. Requires k < global count; NaN not allowed.
  static double KthSmallest(
    std::vector<double>& local, std::uint64_t k, const RankReduction& ranks);

  /// Lower median of the union of all ranks' values; NaN when all are empty.
  static double Median(std::vector<double>& local, const RankReduction& ranks);

  /// Number of values over all ranks.
  static std::uint64_t GlobalCount(std::size_t localCount, const RankReduction& ranks);
};

} // namespace raysuite::fluid
