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

BoundaryTrees BoundaryTrees::Compute(const GridBlock& block, const GridTopology& grid,
  const VertexOrder& order, const KeyOf& key, const ValueOf& value,
  const std::vector<GridBlock>& otherBlocks)
{
  BoundaryTrees t;
  tbb::parallel_invoke([&] { t.Join = MergeTree::Compute(MergeTree::Kind::Join, grid, order); },
    [&] { t.Split = MergeTree::Compute(MergeTree::Kind::Split, grid, order); });
  const auto n = std::uint32_t(order.Sorted.size());
  t.Kept.assign(n, 0);
  for (const GridBlock& other : otherBlocks)
    block.MarkShared(other, t.Kept);
  std::size_t count = 0;
  for (std::uint32_t v = 0; v < n; ++v)
    if (t.Kept[v] || block.OnInnerFace(v) || Critical(t.Join, v) || Critical(t.Split, v))
    {
      t.Kept[v] = 1;
      ++count;
    }
  t.Vertices.reserve(count);
  auto global = [&](std::uint32_t u) { return u == NoVertex ? NoVertex : block.GlobalId(u); };
  for (std::uint32_t v = 0; v < n; ++v)
    if (t.Kept[v])
      t.Vertices.push_back({ key(v), block.GlobalId(v), global(NextKept(t.Join, t.Kept, v)),
        global(NextKept(t.Split, t.Kept, v)), value(v) });
  return t;
}

} // namespace raysuite::ctdi
