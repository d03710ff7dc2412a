// SPDX-License-Identifier: BSD-3-Clause
#include "MergeTree.h"

#include "LinkComponents.h"

namespace raysuite::ctdi
{

MergeTree MergeTree::Compute(Kind kind, const GridTopology& grid, const VertexOrder& order)
{
  return Compute(kind, &grid, order, Adjacency{});
}

MergeTree MergeTree::Compute(
  Kind kind, const GridTopology* grid, const VertexOrder& order, const Adjacency& extra)
{
  const std::size_t n = order.Sorted.size();
  const std::size_t gridVertices = grid ? std::size_t(grid->VertexCount()) : 0;
  MergeTree tree;
  tree.Next.assign(n, NoVertex);
  tree.Children.assign(n, 0);
  // Union-find over the swept vertices. The vertex just swept always becomes
  // the root of what it joins, so a set's root is its newest (lowest in the
  // join sweep) vertex, the one the next arc starts from.
  std::vector<std::uint32_t> parent(n);
  auto find = [&parent](std::uint32_t x)
  {
    while (parent[x] != x)
    {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  };
  const std::uint32_t* rank = order.Rank.data();
  const LinkComponents& link = LinkComponents::Freudenthal();
  auto sweep = [&](std::uint32_t v, std::uint32_t r, auto swept)
  {
    parent[v] = v;
    auto join = [&](std::uint32_t u)
    {
      const std::uint32_t root = find(u);
      if (root != v)
      {
        tree.Next[root] = v;
        ++tree.Children[v];
        parent[root] = v;
      }
    };
    if (v < gridVertices)
    {
      std::uint32_t neighbor[GridTopology::NeighborCount];
      unsigned mask = 0;
      grid->ForEachIndexedNeighbor(v,
        [&](int k, std::uint32_t u)
        {
          neighbor[k] = u;
          mask |= unsigned(swept(rank[u], r)) << k;
        });
      // One lookup per component of the swept part of the link.
      for (unsigned reps = link.Representatives(std::uint16_t(mask)); reps; reps &= reps - 1)
        join(neighbor[__builtin_ctz(reps)]);
    }
    if (!extra.Offsets.empty())
      for (std::uint32_t e = extra.Offsets[v]; e < extra.Offsets[v + 1]; ++e)
        if (swept(rank[extra.Targets[e]], r))
          join(extra.Targets[e]);
  };
  if (kind == Kind::Join)
    for (std::size_t r = n; r-- > 0;)
      sweep(
        order.Sorted[r], std::uint32_t(r), [](std::uint32_t a, std::uint32_t b) { return a > b; });
  else
    for (std::size_t r = 0; r < n; ++r)
      sweep(
        order.Sorted[r], std::uint32_t(r), [](std::uint32_t a, std::uint32_t b) { return a < b; });
  return tree;
}

} // namespace raysuite::ctdi
