// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "BranchSimplification.h"

#include "LdiBundle.h"

#include <cstdint>
#include <vector>

namespace raysuite::ctdi
{

/// Simplification of a stored depth image (thesis 4.4, viewer side): the
/// branches of the bundle are simplified further, every fragment's branch is
/// replaced by its nearest kept ancestor, and where a pixel then holds the
/// same branch twice in a row the farther fragment goes (the regions merged).
struct FragmentRemapping
{
  /// What BranchSimplification needs from the stored branches (their
  /// volumes summed over stored descendants).
  static std::vector<BranchSummary> Summaries(const std::vector<ldi::Branch>& branches);

  /// Kept branches in their stored (depth-first) order with parents
  /// renumbered and volumes of discarded descendants added; map[old] = new
  /// position of the branch's nearest kept ancestor.
  static std::vector<ldi::Branch> Simplify(const std::vector<ldi::Branch>& branches,
    const BranchSimplification& simplification, std::vector<std::uint32_t>& map);

  /// The view with fragment branches mapped and consecutive duplicates removed.
  static ldi::View Remap(const ldi::View& view, const std::vector<std::uint32_t>& map);
};

} // namespace raysuite::ctdi
