// SPDX-License-Identifier: BSD-3-Clause
#include "FragmentRemapping.h"

#include <algorithm>
#include <stdexcept>

namespace raysuite::ctdi
{

std::vector<BranchSummary> FragmentRemapping::Summaries(const std::vector<ldi::Branch>& branches)
{
  std::vector<BranchSummary> out(branches.size());
  for (std::size_t b = 0; b < branches.size(); ++b)
  {
    const auto& br = branches[b];
    out[b] = { br.Parent, br.Persistence, std::uint64_t(std::max<std::int64_t>(0, br.Volume)),
      br.Depth, std::min(br.SaddleValue, br.ExtremumValue),
      std::max(br.SaddleValue, br.ExtremumValue) };
  }
  // Depth-first order: children after parents, so one backward pass sums.
  for (std::size_t b = branches.size(); b-- > 0;)
    if (branches[b].Parent >= 0)
      out[std::size_t(branches[b].Parent)].SubtreeVolume += out[b].SubtreeVolume;
  return out;
}

std::vector<ldi::Branch> FragmentRemapping::Simplify(const std::vector<ldi::Branch>& branches,
  const BranchSimplification& simplification, std::vector<std::uint32_t>& map)
{
  const std::size_t n = branches.size();
  if (simplification.Representative.size() != n)
    throw std::invalid_argument("simplification of another branch list");
  std::vector<std::int64_t> position(n, -1);
  std::vector<ldi::Branch> kept;
  for (std::size_t b = 0; b < n; ++b)
    if (simplification.Kept[b])
    {
      position[b] = std::int64_t(kept.size());
      ldi::Branch br = branches[b];
      br.Parent = br.Parent >= 0 ? position[std::size_t(br.Parent)] : -1;
      if (branches[b].Parent >= 0 && br.Parent < 0)
        throw std::invalid_argument("a kept branch has a discarded parent");
      br.Volume = 0;
      kept.push_back(br);
    }
  map.resize(n);
  for (std::size_t b = 0; b < n; ++b)
  {
    const std::int64_t p = position[simplification.Representative[b]];
    if (p < 0)
      throw std::invalid_argument("a branch's representative was discarded");
    map[b] = std::uint32_t(p);
    kept[std::size_t(p)].Volume += branches[b].Volume;
  }
  return kept;
}

ldi::View FragmentRemapping::Remap(const ldi::View& view, const std::vector<std::uint32_t>& map)
{
  ldi::View out;
  out.Cam = view.Cam;
  out.Counts.resize(view.Counts.size());
  const bool scalars = !view.Scalars.empty();
  out.Depth.reserve(view.Depth.size());
  out.BranchIds.reserve(view.BranchIds.size());
  out.Normals.reserve(view.Normals.size());
  std::size_t f = 0;
  for (std::size_t p = 0; p < view.Counts.size(); ++p)
  {
    std::uint32_t count = 0, previous = UINT32_MAX;
    for (std::uint32_t k = 0; k < view.Counts[p]; ++k, ++f)
    {
      if (view.BranchIds[f] >= map.size())
        throw std::invalid_argument("fragment branch id out of range");
      const std::uint32_t b = map[view.BranchIds[f]];
      if (b == previous)
        continue; // same region as the closer fragment before it
      previous = b;
      out.Depth.push_back(view.Depth[f]);
      out.BranchIds.push_back(b);
      out.Normals.push_back(view.Normals[f]);
      if (scalars)
        out.Scalars.push_back(view.Scalars[f]);
      ++count;
    }
    out.Counts[p] = count;
  }
  return out;
}

} // namespace raysuite::ctdi
