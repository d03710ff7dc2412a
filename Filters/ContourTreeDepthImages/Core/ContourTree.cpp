// SPDX-License-Identifier: BSD-3-Clause
#include "ContourTree.h"

#include <algorithm>
#include <stdexcept>

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

namespace raysuite::ctdi
{

ContourTree ContourTree::Compute(const GridTopology& grid, const VertexOrder& order)
{
  MergeTree join, split;
  tbb::parallel_invoke([&] { join = MergeTree::Compute(MergeTree::Kind::Join, grid, order); },
    [&] { split = MergeTree::Compute(MergeTree::Kind::Split, grid, order); });
  const std::vector<std::uint32_t> arcs = Merge(std::move(join), std::move(split));
  return Reduce(arcs, order);
}

std::vector<std::uint32_t> ContourTree::Merge(MergeTree&& join, MergeTree&& split)
{
  const std::size_t n = join.Next.size();
  std::vector<std::uint32_t> arcs(n, NoVertex);
  if (n == 0)
    return arcs;
  // Pruned vertices are skipped lazily: a pruned vertex had at most one
  // child in the tree it is removed from, so following Next past it (with
  // path halving) reaches the neighbour the child now has.
  std::vector<std::uint8_t> pruned(n, 0);
  auto live = [&pruned](std::vector<std::uint32_t>& next, std::uint32_t x)
  {
    std::uint32_t y = next[x];
    while (y != NoVertex && pruned[y])
    {
      const std::uint32_t z = next[y];
      next[x] = z;
      y = z;
    }
    return y;
  };
  std::vector<std::uint32_t> leaves;
  leaves.reserve(n / 8 + 16);
  for (std::uint32_t v = 0; v < n; ++v)
    if (join.Children[v] + split.Children[v] == 1)
      leaves.push_back(v);
  std::size_t head = 0, remaining = n;
  while (remaining > 1)
  {
    if (head == leaves.size())
      throw std::logic_error("contour tree merge ran out of leaves");
    const std::uint32_t x = leaves[head++];
    // An upper leaf (no join children) hangs from its join-tree neighbour
    // below, a lower leaf from its split-tree neighbour above.
    const bool upper = join.Children[x] == 0;
    const std::uint32_t y = upper ? live(join.Next, x) : live(split.Next, x);
    if (y == NoVertex)
      throw std::logic_error("contour tree merge found a leaf without a neighbour");
    arcs[x] = y;
    pruned[x] = 1;
    --remaining;
    if (upper)
      --join.Children[y];
    else
      --split.Children[y];
    if (join.Children[y] + split.Children[y] == 1)
      leaves.push_back(y);
  }
  return arcs;
}

ContourTree ContourTree::Reduce(const std::vector<std::uint32_t>& arcs, const VertexOrder& order)
{
  const std::size_t n = arcs.size();
  const std::uint32_t* rank = order.Rank.data();
  ContourTree tree;
  tree.VertexArc.assign(n, 0);
  // Degrees below and above; a vertex is regular with exactly one of each.
  std::vector<std::uint8_t> up(n, 0), down(n, 0);
  for (std::uint32_t x = 0; x < n; ++x)
    if (arcs[x] != NoVertex)
    {
      const std::uint32_t y = arcs[x];
      const bool xAbove = rank[x] > rank[y];
      ++(xAbove ? down[x] : up[x]);
      ++(xAbove ? up[y] : down[y]);
    }
  auto regular = [&](std::uint32_t v) { return up[v] == 1 && down[v] == 1; };
  for (std::uint32_t v : order.Sorted)
    if (!regular(v))
    {
      if (tree.Supernodes.size() >= SupernodeFlag)
        throw std::runtime_error("contour tree has more than 2^31 supernodes");
      tree.VertexArc[v] = SupernodeFlag | std::uint32_t(tree.Supernodes.size());
      tree.Supernodes.push_back(v);
    }
  // The one neighbour below each regular vertex; supernode-supernode arcs
  // become superarcs without interior right away.
  std::vector<std::uint32_t> below(n, NoVertex);
  for (std::uint32_t x = 0; x < n; ++x)
    if (arcs[x] != NoVertex)
    {
      std::uint32_t lo = x, hi = arcs[x];
      if (rank[lo] > rank[hi])
        std::swap(lo, hi);
      if (regular(hi))
        below[hi] = lo;
      else if (!regular(lo))
        tree.Superarcs.push_back(
          { tree.VertexArc[lo] & ~SupernodeFlag, tree.VertexArc[hi] & ~SupernodeFlag, 0 });
    }
  // Regular vertices bottom up: a vertex continues the superarc of the
  // vertex below it, or starts one at the supernode below it.
  for (std::uint32_t v : order.Sorted)
  {
    if (!regular(v))
      continue;
    const std::uint32_t w = below[v];
    if (regular(w))
      tree.VertexArc[v] = tree.VertexArc[w];
    else
    {
      tree.VertexArc[v] = std::uint32_t(tree.Superarcs.size());
      tree.Superarcs.push_back({ tree.VertexArc[w] & ~SupernodeFlag, UINT32_MAX, 0 });
    }
    ++tree.Superarcs[tree.VertexArc[v]].Interior;
  }
  // The supernode above the top regular vertex of each superarc.
  for (std::uint32_t x = 0; x < n; ++x)
    if (arcs[x] != NoVertex)
    {
      std::uint32_t lo = x, hi = arcs[x];
      if (rank[lo] > rank[hi])
        std::swap(lo, hi);
      if (regular(lo) && !regular(hi))
        tree.Superarcs[tree.VertexArc[lo]].High = tree.VertexArc[hi] & ~SupernodeFlag;
    }
  tree.NumberSuperarcs();
  return tree;
}

void ContourTree::NumberSuperarcs()
{
  // By (Low, High): a tree has one arc per pair, so the numbering depends
  // on the tree alone, not on the order its vertices were visited in.
  const std::size_t na = Superarcs.size();
  std::vector<std::uint32_t> byEnds(na), renamed(na);
  for (std::uint32_t a = 0; a < na; ++a)
    byEnds[a] = a;
  std::sort(byEnds.begin(), byEnds.end(),
    [this](std::uint32_t a, std::uint32_t b)
    {
      return Superarcs[a].Low < Superarcs[b].Low ||
        (Superarcs[a].Low == Superarcs[b].Low && Superarcs[a].High < Superarcs[b].High);
    });
  std::vector<Superarc> sorted(na);
  for (std::uint32_t i = 0; i < na; ++i)
  {
    sorted[i] = Superarcs[byEnds[i]];
    renamed[byEnds[i]] = i;
  }
  Superarcs = std::move(sorted);
  tbb::parallel_for(std::size_t(0), VertexArc.size(),
    [&](std::size_t v)
    {
      if (!(VertexArc[v] & SupernodeFlag))
        VertexArc[v] = renamed[VertexArc[v]];
    });
}

} // namespace raysuite::ctdi
