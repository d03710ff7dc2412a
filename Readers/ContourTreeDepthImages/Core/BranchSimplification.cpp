// SPDX-License-Identifier: BSD-3-Clause
#include "BranchSimplification.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

namespace raysuite::ctdi
{

BranchSimplification BranchSimplification::Compute(const std::vector<BranchSummary>& branches,
  const SimplificationOptions& options, double valueMin, double valueMax)
{
  const std::size_t n = branches.size();
  BranchSimplification result;
  result.Kept.assign(n, 0);
  result.Representative.resize(n);
  if (n == 0)
    return result;
  if (options.PersistenceThreshold < 0)
    throw std::invalid_argument("the persistence threshold must not be negative");
  if (options.SelectRange && !(options.RangeLow <= options.RangeHigh))
    throw std::invalid_argument("the selected value range is empty");
  std::int64_t root = -1;
  for (std::size_t b = 0; b < n; ++b)
  {
    const std::int64_t p = branches[b].Parent;
    if (p == -1)
    {
      if (root != -1)
        throw std::invalid_argument("branch decomposition has more than one root");
      root = std::int64_t(b);
    }
    else if (p < 0 || p >= std::int64_t(n) || p == std::int64_t(b))
      throw std::invalid_argument(
        "branch " + std::to_string(b) + " has an invalid parent " + std::to_string(p));
  }
  if (root == -1)
    throw std::invalid_argument("branch decomposition has no root");

  const double persistence = options.PersistenceIsRelative
    ? options.PersistenceThreshold * (valueMax - valueMin)
    : options.PersistenceThreshold;
  auto passes = [&](const BranchSummary& b)
  {
    if (b.Persistence < persistence || b.SubtreeVolume < options.VolumeThreshold)
      return false;
    return !options.SelectRange || (b.High >= options.RangeLow && b.Low <= options.RangeHigh);
  };
  std::vector<std::uint32_t> order;
  order.reserve(n);
  for (std::uint32_t b = 0; b < n; ++b)
    if (std::int64_t(b) != root && passes(branches[b]))
      order.push_back(b);
  const bool byVolume = options.SortBy == SimplificationOptions::Measure::Volume;
  std::sort(order.begin(), order.end(),
    [&](std::uint32_t a, std::uint32_t b)
    {
      const BranchSummary &x = branches[a], &y = branches[b];
      if (byVolume ? x.SubtreeVolume != y.SubtreeVolume : x.Persistence != y.Persistence)
        return byVolume ? x.SubtreeVolume > y.SubtreeVolume : x.Persistence > y.Persistence;
      if (x.Depth != y.Depth)
        return x.Depth < y.Depth;
      return a < b;
    });
  std::vector<std::uint8_t> selected(n, 0);
  selected[root] = 1;
  const std::size_t limit = options.MaximumBranches ? options.MaximumBranches - 1 : order.size();
  for (std::size_t i = 0; i < std::min(limit, order.size()); ++i)
    selected[order[i]] = 1;

  // Top down: a branch stays if it was selected and its parent stayed.
  std::vector<std::uint32_t> byDepth(n);
  std::iota(byDepth.begin(), byDepth.end(), 0u);
  std::stable_sort(byDepth.begin(), byDepth.end(),
    [&](std::uint32_t a, std::uint32_t b) { return branches[a].Depth < branches[b].Depth; });
  for (std::uint32_t b : byDepth)
  {
    const std::int64_t p = branches[b].Parent;
    if (p == -1)
    {
      result.Kept[b] = 1;
      result.Representative[b] = b;
      continue;
    }
    if (branches[p].Depth >= branches[b].Depth)
      throw std::invalid_argument("branch " + std::to_string(b) + " is not deeper than its parent");
    result.Kept[b] = selected[b] && result.Kept[p];
    result.Representative[b] = result.Kept[b] ? b : result.Representative[p];
  }
  result.KeptCount = std::size_t(std::count(result.Kept.begin(), result.Kept.end(), 1));
  return result;
}

} // namespace raysuite::ctdi
