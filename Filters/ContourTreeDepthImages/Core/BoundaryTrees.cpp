// SPDX-License-Identifier: BSD-3-Clause
#include "BoundaryTrees.h"

#include "MergeTree.h"

#include <tbb/parallel_invoke.h>

namespace raysuite::ctdi
{

namespace
{
bool Critical(const MergeTree& t, std::uint32_t v)
{
  return t.Children[v] != 1 || t.Next[v] == NoVertex;
}

/// The first kept vertex past v towards the root: the vertices skipped
/// have one child each, so every chain is walked once overall.
std::uint32_t NextKept(const MergeTree& t, const std::vector<std::uint8_t>& kept, std::uint32_t v)
{
  std::uint32_t u = t.Next[v];
  while (u != NoVertex && !kept[u])
    u = t.Next[u];
  return u;
}
} // namespace

std::vector<BoundaryVertex> BoundaryTrees::Compute(const GridBlock& block, const GridTopology& grid,
  const VertexOrder& order, const KeyOf& key, const ValueOf& value, const std::vector<GridBlock>& blocks)
{
  MergeTree join, split;
  tbb::parallel_invoke([&] { join = MergeTree::Compute(MergeTree::Kind::Join, grid, order); },
    [&] { split = MergeTree::Compute(MergeTree::Kind::Split, grid, order); });
  const auto n = std::uint32_t(order.Sorted.size());
  std::vector<std::uint8_t> kept(n, 0);
  for (const GridBlock& other : blocks)
    block.MarkInnerFacesOf(other, kept);
  std::size_t count = 0;
  for (std::uint32_t v = 0; v < n; ++v)
    if (kept[v] || block.OnInnerFace(v) || Critical(join, v) || Critical(split, v))
    {
      kept[v] = 1;
      ++count;
    }
  std::vector<BoundaryVertex> out;
  out.reserve(count);
  auto global = [&](std::uint32_t u) { return u == NoVertex ? NoVertex : block.GlobalId(u); };
  for (std::uint32_t v = 0; v < n; ++v)
    if (kept[v])
      out.push_back({ key(v), block.GlobalId(v), global(NextKept(join, kept, v)),
        global(NextKept(split, kept, v)), value(v) });
  return out;
}

} // namespace raysuite::ctdi
