// SPDX-License-Identifier: BSD-3-Clause
#include "BlockContourTree.h"

#include "MergeTree.h"

#include <algorithm>
#include <memory>
#include <stdexcept>

#include <tbb/parallel_invoke.h>
#include <tbb/parallel_sort.h>

namespace raysuite::ctdi
{

namespace
{
/// The vertices of the other blocks that this block does not hold, once
/// each, in vertex order; they are numbered after the block's own.
std::vector<BoundaryVertex> ForeignVertices(
  const GridBlock& block, const std::vector<BoundaryVertex>& others)
{
  std::vector<BoundaryVertex> foreign;
  for (const auto& b : others)
    if (block.Empty() || block.LocalIndex(b.Id) < 0)
      foreign.push_back(b);
  tbb::parallel_sort(foreign.begin(), foreign.end());
  foreign.erase(std::unique(foreign.begin(), foreign.end(),
                  [](const BoundaryVertex& a, const BoundaryVertex& b) { return a.Id == b.Id; }),
    foreign.end());
  return foreign;
}

/// Global id -> index in the glued graph (block first, then foreign).
class GluedIndex
{
public:
  GluedIndex(const GridBlock& block, const std::vector<BoundaryVertex>& foreign)
    : Block(block)
    , Local(std::uint32_t(block.VertexCount()))
  {
    ById.reserve(foreign.size());
    for (std::uint32_t i = 0; i < foreign.size(); ++i)
      ById.emplace_back(foreign[i].Id, Local + i);
    std::sort(ById.begin(), ById.end());
  }
  std::uint32_t operator()(std::uint32_t id) const
  {
    if (!Block.Empty())
      if (const std::int64_t l = Block.LocalIndex(id); l >= 0)
        return std::uint32_t(l);
    const auto it =
      std::lower_bound(ById.begin(), ById.end(), std::make_pair(id, std::uint32_t(0)));
    if (it == ById.end() || it->first != id)
      throw std::logic_error("a boundary tree names a vertex no block sent");
    return it->second;
  }

private:
  const GridBlock& Block;
  std::uint32_t Local;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> ById;
};

/// The block's own order merged with the foreign vertices' (both sorted).
VertexOrder GluedOrder(const GridBlock& block, const VertexOrder& order,
  const BoundaryTrees::KeyOf& key, const std::vector<BoundaryVertex>& foreign)
{
  const std::size_t local = order.Sorted.size(), n = local + foreign.size();
  VertexOrder glued;
  glued.Sorted.resize(n);
  glued.Rank.resize(n);
  std::size_t i = 0, j = 0;
  for (std::size_t r = 0; r < n; ++r)
  {
    bool takeLocal = j == foreign.size();
    if (!takeLocal && i < local)
    {
      const std::uint32_t v = order.Sorted[i];
      const std::uint64_t k = key(v);
      takeLocal = k < foreign[j].Key || (k == foreign[j].Key && block.GlobalId(v) < foreign[j].Id);
    }
    const std::uint32_t v = takeLocal ? order.Sorted[i++] : std::uint32_t(local + j++);
    glued.Sorted[r] = v;
    glued.Rank[v] = std::uint32_t(r);
  }
  return glued;
}
/// The kept vertices (this block's and the foreign ones), numbered in
/// vertex order: the graph the boundary trees are glued on.
class KeptVertices
{
public:
  KeptVertices(const VertexOrder& glued, const std::vector<std::uint8_t>& kept)
  {
    const std::size_t local = kept.size();
    for (std::uint32_t d : glued.Sorted)
      if (d >= local || kept[d])
        Dense.push_back(d);
    ByDense.reserve(Dense.size());
    for (std::uint32_t i = 0; i < Dense.size(); ++i)
      ByDense.emplace_back(Dense[i], i);
    std::sort(ByDense.begin(), ByDense.end());
  }
  std::size_t Size() const { return Dense.size(); }
  std::uint32_t DenseOf(std::uint32_t i) const { return Dense[i]; }
  std::uint32_t Of(std::uint32_t dense) const
  {
    const auto it =
      std::lower_bound(ByDense.begin(), ByDense.end(), std::make_pair(dense, std::uint32_t(0)));
    if (it == ByDense.end() || it->first != dense)
      throw std::logic_error("a boundary tree names a vertex this block does not keep");
    return it->second;
  }

private:
  std::vector<std::uint32_t> Dense;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> ByDense;
};

/// The global join (or split) tree restricted to the kept vertices: the
/// tree of the graph of every block's reduced tree, this one's included.
MergeTree KeptTree(bool join, const std::vector<BoundaryVertex>& mine,
  const std::vector<BoundaryVertex>& others, const GluedIndex& index, const KeptVertices& kept)
{
  const std::size_t m = kept.Size();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto* list : { &mine, &others })
    for (const auto& b : *list)
      if (const std::uint32_t next = join ? b.JoinNext : b.SplitNext; next != NoVertex)
      {
        const std::uint32_t u = kept.Of(index(b.Id)), w = kept.Of(index(next));
        edges.emplace_back(u, w);
        edges.emplace_back(w, u);
      }
  MergeTree::Adjacency adjacency;
  adjacency.Offsets.assign(m + 1, 0);
  for (const auto& e : edges)
    ++adjacency.Offsets[e.first + 1];
  for (std::size_t v = 0; v < m; ++v)
    adjacency.Offsets[v + 1] += adjacency.Offsets[v];
  adjacency.Targets.resize(edges.size());
  std::vector<std::uint32_t> fill(adjacency.Offsets.begin(), adjacency.Offsets.end() - 1);
  for (const auto& e : edges)
    adjacency.Targets[fill[e.first]++] = e.second;
  VertexOrder order; // kept vertices are numbered in vertex order
  order.Sorted.resize(m);
  for (std::uint32_t i = 0; i < m; ++i)
    order.Sorted[i] = i;
  order.Rank = order.Sorted;
  return MergeTree::Compute(
    join ? MergeTree::Kind::Join : MergeTree::Kind::Split, nullptr, order, adjacency);
}

/// The block's augmented tree (local) turned into the global one restricted
/// to the glued vertices. Between two kept vertices the block's tree is a
/// chain of regular vertices, and those lie, in vertex order, on the global
/// path that leaves the upper kept vertex (they are connected to it at
/// their own level): each is placed on the edge of the kept tree that spans
/// its value, in vertex order with the other chains placed on that edge.
MergeTree Augment(MergeTree&& local, const MergeTree& keptTree, const KeptVertices& kept,
  const std::vector<std::uint8_t>& isKept, const VertexOrder& glued, bool join)
{
  const std::size_t n = isKept.size(), m = kept.Size();
  const std::uint32_t* rank = glued.Rank.data();
  auto beyond = [&](std::uint32_t a, std::uint32_t b)
  { return join ? rank[a] > rank[b] : rank[a] < rank[b]; };
  MergeTree tree = std::move(local);
  tree.Next.resize(glued.Sorted.size(), NoVertex);
  // One walk down every chain, next to the kept path below its top, links
  // each regular vertex after the last one placed on the same kept edge (a
  // regular vertex's own link is read before it is rewritten; kept
  // vertices' links are written last). Edges that chains from several kept
  // vertices share may get their vertices out of order: sorted afterwards.
  std::vector<std::uint32_t> head(m, NoVertex), tail(m, NoVertex);
  std::vector<std::uint32_t> unsorted;
  for (std::uint32_t i = 0; i < m; ++i)
  {
    const std::uint32_t top = kept.DenseOf(i);
    if (top >= n)
      continue;
    std::uint32_t c = i;
    for (std::uint32_t v = tree.Next[top]; v != NoVertex && !isKept[v];)
    {
      const std::uint32_t below = tree.Next[v];
      while (keptTree.Next[c] != NoVertex && beyond(kept.DenseOf(keptTree.Next[c]), v))
        c = keptTree.Next[c];
      if (head[c] == NoVertex)
        head[c] = v;
      else
      {
        if (beyond(v, tail[c]))
          unsorted.push_back(c);
        tree.Next[tail[c]] = v;
      }
      tail[c] = v;
      v = below;
    }
  }
  std::sort(unsorted.begin(), unsorted.end());
  unsorted.erase(std::unique(unsorted.begin(), unsorted.end()), unsorted.end());
  std::vector<std::uint32_t> onEdge;
  for (const std::uint32_t c : unsorted)
  {
    onEdge.assign(1, head[c]);
    while (onEdge.back() != tail[c])
      onEdge.push_back(tree.Next[onEdge.back()]);
    std::sort(
      onEdge.begin(), onEdge.end(), [&](std::uint32_t a, std::uint32_t b) { return beyond(a, b); });
    head[c] = onEdge.front();
    for (std::size_t k = 0; k + 1 < onEdge.size(); ++k)
      tree.Next[onEdge[k]] = onEdge[k + 1];
    tail[c] = onEdge.back();
  }
  for (std::uint32_t i = 0; i < m; ++i)
  {
    const std::uint32_t below =
      keptTree.Next[i] == NoVertex ? NoVertex : kept.DenseOf(keptTree.Next[i]);
    if (head[i] == NoVertex)
      tree.Next[kept.DenseOf(i)] = below;
    else
    {
      tree.Next[kept.DenseOf(i)] = head[i];
      tree.Next[tail[i]] = below;
    }
  }
  tree.Children.assign(tree.Next.size(), 0);
  for (std::uint32_t next : tree.Next)
    if (next != NoVertex)
      ++tree.Children[next];
  return tree;
}
} // namespace

ContourTree BlockContourTree::Compute(const GridBlock& block, VertexOrder&& order,
  const BoundaryTrees::KeyOf& key, const BoundaryTrees::ValueOf& value, BoundaryTrees&& mine,
  const std::vector<BoundaryVertex>& others, const std::vector<std::uint8_t>& counted,
  std::vector<double>& supernodeValues)
{
  const std::vector<BoundaryVertex> foreign = ForeignVertices(block, others);
  const GluedIndex index(block, foreign);
  const std::size_t local = order.Sorted.size(), n = local + foreign.size();
  if (n == 0)
    throw std::invalid_argument("no block holds any vertex");
  const VertexOrder glued = GluedOrder(block, order, key, foreign);
  order = VertexOrder();      // the glued order replaces it
  mine.Kept.resize(local, 0); // an empty block keeps nothing
  mine.Join.Next.resize(local, NoVertex);
  mine.Split.Next.resize(local, NoVertex);
  MergeTree join, split;
  {
    const KeptVertices kept(glued, mine.Kept);
    tbb::parallel_invoke(
      [&]
      {
        join = Augment(std::move(mine.Join), KeptTree(true, mine.Vertices, others, index, kept),
          kept, mine.Kept, glued, true);
      },
      [&]
      {
        split = Augment(std::move(mine.Split), KeptTree(false, mine.Vertices, others, index, kept),
          kept, mine.Kept, glued, false);
      });
  }
  ContourTree tree =
    ContourTree::Reduce(ContourTree::Merge(std::move(join), std::move(split)), glued);

  // Back to global terms: supernode ids and values, the block's vertices only.
  supernodeValues.resize(tree.Supernodes.size());
  for (auto& s : tree.Supernodes)
  {
    const std::size_t i = &s - tree.Supernodes.data();
    supernodeValues[i] = s < local ? value(s) : foreign[s - local].Value;
    s = s < local ? block.GlobalId(s) : foreign[s - local].Id;
  }
  tree.VertexArc.resize(local);
  for (auto& a : tree.Superarcs)
    a.Interior = 0;
  for (std::size_t v = 0; v < local; ++v)
    if (counted[v] && !(tree.VertexArc[v] & ContourTree::SupernodeFlag))
      ++tree.Superarcs[tree.VertexArc[v]].Interior;
  return tree;
}

} // namespace raysuite::ctdi
