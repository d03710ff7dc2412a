// SPDX-License-Identifier: BSD-3-Clause
#include "DepthImageScene.h"

#include <algorithm>
#include <stdexcept>

#include <tbb/parallel_for.h>

namespace raysuite::ctdi
{

DepthImageScene::DepthImageScene(const ContourTreeSegmentation& s, const GridTopology& grid,
  std::vector<float> values, const std::array<double, 3>& origin,
  const std::array<double, 3>& spacing)
  : DepthImageScene(s, BlockPlacement{ grid.Dimensions(), { 0, 0, 0 }, { 0, 0, 0 } },
      std::move(values), origin, spacing)
{
}

DepthImageScene::DepthImageScene(const ContourTreeSegmentation& s, const BlockPlacement& block,
  std::vector<float> values, const std::array<double, 3>& origin,
  const std::array<double, 3>& spacing)
  : Values(std::move(values))
{
  const bool empty = block.Dims[0] < 1 || block.Dims[1] < 1 || block.Dims[2] < 1;
  const std::size_t n = empty ? 0 : std::size_t(block.VertexCount());
  if (Values.size() != n || s.Tree.VertexArc.size() != n)
    throw std::invalid_argument("segmentation and field sizes differ from the grid");
  const auto& branches = s.Decomposition.Branches;
  const auto& rep = s.Simplification.Representative;
  const std::size_t nb = branches.size();

  // Kept branches depth first, children by id; the region of a kept branch
  // includes its discarded descendants.
  std::vector<std::vector<std::uint32_t>> children(nb);
  std::vector<std::uint64_t> region(nb, 0);
  std::int64_t root = -1;
  for (std::uint32_t b = 0; b < nb; ++b)
  {
    region[rep[b]] += branches[b].Volume;
    if (!s.Simplification.Kept[b])
      continue;
    if (branches[b].Parent == -1)
      root = b;
    else
      children[std::size_t(branches[b].Parent)].push_back(b);
  }
  Position.assign(nb, -1);
  std::vector<std::uint32_t> stack;
  if (root >= 0)
    stack.push_back(std::uint32_t(root));
  while (!stack.empty())
  {
    const std::uint32_t b = stack.back();
    stack.pop_back();
    const auto& br = branches[b];
    Position[b] = std::int64_t(StoredBranches.size());
    StoredBranches.push_back(
      { std::int64_t(b), br.Parent == -1 ? -1 : Position[std::size_t(br.Parent)],
        std::int64_t(s.Tree.Supernodes[br.Saddle]), std::int64_t(s.Tree.Supernodes[br.Extremum]),
        br.SaddleValue, br.ExtremumValue, br.Persistence, std::int64_t(region[b]), br.Depth });
    for (auto it = children[b].rbegin(); it != children[b].rend(); ++it)
      stack.push_back(*it);
  }

  auto stored = [&](std::uint32_t branch) { return std::uint32_t(Position[rep[branch]]); };
  VertexBranch.resize(n);
  tbb::parallel_for(std::size_t(0), n,
    [&](std::size_t v) { VertexBranch[v] = stored(s.UnsimplifiedBranch(std::uint32_t(v))); });
  Volume.Dims = block.Dims;
  Volume.Offset = block.Offset;
  Volume.WholeDims = block.WholeDims;
  Volume.Origin = origin;
  Volume.Spacing = spacing;
  Volume.Values = Values.data();
  Volume.VertexBranch = VertexBranch.data();
  Volume.VertexArc = s.Tree.VertexArc.data();
  Volume.SuperarcBranch.resize(s.Tree.Superarcs.size());
  for (std::size_t a = 0; a < s.Tree.Superarcs.size(); ++a)
    Volume.SuperarcBranch[a] = stored(s.Decomposition.SuperarcBranch[a]);
  Volume.SupernodeBranch.resize(s.Tree.Supernodes.size());
  for (std::size_t i = 0; i < s.Tree.Supernodes.size(); ++i)
    Volume.SupernodeBranch[i] = stored(s.Decomposition.SupernodeBranch[i]);
  std::vector<std::uint32_t> low, high;
  for (const auto& a : s.Tree.Superarcs)
  {
    low.push_back(a.Low);
    high.push_back(a.High);
  }
  Locator = std::make_unique<MonotonePathLocator>(s.SupernodeValues, low, high);
  Renderer = std::make_unique<LayeredDepthRenderer>(Volume, *Locator);
}

} // namespace raysuite::ctdi
