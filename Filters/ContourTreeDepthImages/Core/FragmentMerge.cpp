// SPDX-License-Identifier: BSD-3-Clause
#include "FragmentMerge.h"

#include <algorithm>
#include <stdexcept>

namespace raysuite::ctdi
{

ldi::View FragmentMerge::Merge(const ldi::Camera& camera,
  const std::vector<const BlockFragments*>& blocks, std::uint32_t maximumLayers,
  bool rootEntryFragments, bool keepEntries)
{
  const std::size_t pixels = std::size_t(camera.Width) * std::size_t(camera.Height);
  std::vector<const BlockFragments*> used;
  bool scalars = false;
  std::size_t total = 0;
  for (const BlockFragments* b : blocks)
  {
    if (!b || b->View.Counts.empty())
      continue;
    const std::size_t n = b->View.Depth.size();
    if (b->View.Counts.size() != pixels || b->Entry.size() != pixels ||
      b->View.BranchIds.size() != n || b->View.Normals.size() != n ||
      (!b->View.Scalars.empty() && b->View.Scalars.size() != n))
      throw std::invalid_argument("a block's fragments do not match the view");
    scalars = scalars || !b->View.Scalars.empty();
    total += n;
    used.push_back(b);
  }
  for (const BlockFragments* b : used)
    if (scalars && b->View.Scalars.empty() && !b->View.Depth.empty())
      throw std::invalid_argument("some blocks stored scalars, others not");

  ldi::View view;
  view.Cam = camera;
  view.Counts.assign(pixels, 0);
  view.Depth.reserve(total);
  view.BranchIds.reserve(total);
  view.Normals.reserve(total);
  if (scalars)
    view.Scalars.reserve(total);
  std::vector<std::size_t> at(used.size(), 0); // next fragment of each block
  struct Run
  {
    float Depth;
    bool Entry;
    std::size_t Block, First, Count;
  };
  std::vector<Run> runs;
  constexpr std::uint32_t None = UINT32_MAX;
  for (std::size_t p = 0; p < pixels; ++p)
  {
    runs.clear();
    for (std::size_t b = 0; b < used.size(); ++b)
    {
      const std::size_t c = used[b]->View.Counts[p];
      if (c)
        runs.push_back({ used[b]->View.Depth[at[b]], used[b]->Entry[p] != 0, b, at[b], c });
      at[b] += c;
    }
    if (runs.size() > 1)
      std::sort(runs.begin(), runs.end(),
        [](const Run& a, const Run& b)
        {
          if (a.Depth != b.Depth)
            return a.Depth < b.Depth;
          if (a.Entry != b.Entry)
            return !a.Entry; // the ray's entry into the grid first
          return a.Block < b.Block;
        });
    std::uint32_t current = rootEntryFragments ? None : 0, kept = 0;
    for (const Run& run : runs)
    {
      const ldi::View& v = used[run.Block]->View;
      for (std::size_t f = run.First; f < run.First + run.Count && kept < maximumLayers; ++f)
      {
        if (f == run.First && run.Entry && !keepEntries && v.BranchIds[f] == current)
          continue; // the ray was in this branch already: no boundary here
        view.Depth.push_back(v.Depth[f]);
        view.BranchIds.push_back(v.BranchIds[f]);
        view.Normals.push_back(v.Normals[f]);
        if (scalars)
          view.Scalars.push_back(v.Scalars[f]);
        current = v.BranchIds[f];
        ++kept;
      }
    }
    view.Counts[p] = kept;
  }
  return view;
}

} // namespace raysuite::ctdi
