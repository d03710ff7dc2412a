// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <vector>

namespace raysuite::ctdi
{

/// What the simplification needs to know of a branch (from a fresh branch
/// decomposition or from one stored in a depth-image bundle).
struct BranchSummary
{
  std::int64_t Parent; ///< -1 for the root
  double Persistence;
  std::uint64_t SubtreeVolume; ///< vertices of the branch and its descendants
  std::int32_t Depth;
  double Low, High; ///< value range spanned by saddle and extremum
};

struct SimplificationOptions
{
  enum class Measure
  {
    Persistence,
    Volume
  };
  Measure SortBy = Measure::Persistence;
  /// Branches kept at most, the root included; 0 = no limit.
  std::size_t MaximumBranches = 256;
  /// Branches below it are discarded; absolute, or a fraction of the value
  /// range when PersistenceIsRelative.
  double PersistenceThreshold = 0;
  bool PersistenceIsRelative = false;
  std::uint64_t VolumeThreshold = 0;
  /// Keep only branches whose [Low, High] meets [RangeLow, RangeHigh].
  bool SelectRange = false;
  double RangeLow = 0, RangeHigh = 0;
};

/// Topological simplification by branch selection (thesis 4.4): branches
/// are sorted by persistence or subtree volume (equal keys: smaller depth
/// first, so children go before their parents), the first ones that pass
/// the thresholds are selected, and a branch stays only if it and all its
/// ancestors were selected. A discarded branch hands its vertices to its
/// nearest kept ancestor. The root always stays.
struct BranchSimplification
{
  std::vector<std::uint8_t> Kept;            ///< per branch
  std::vector<std::uint32_t> Representative; ///< per branch: nearest kept ancestor (itself if kept)
  std::size_t KeptCount = 0;

  static BranchSimplification Compute(const std::vector<BranchSummary>& branches,
    const SimplificationOptions& options, double valueMin, double valueMax);
};

} // namespace raysuite::ctdi
