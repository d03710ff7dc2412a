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
std::vector<BoundaryVertex> ForeignVertices(const GridBlock& block, const std::vector<BoundaryVertex>& others)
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
    const auto it = std::lower_bound(ById.begin(), ById.end(), std::make_pair(id, std::uint32_t(0)));
    if (it == ById.end() || it->first != id)
      throw std::logic_error("a boundary tree names a vertex no block sent");
    return it->second;
  }

private:
  const GridBlock& Block;
  std::uint32_t Local;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> ById;
};

/// The other blocks' reduced join (or split) trees as edges of the graph.
MergeTree::Adjacency ExtraEdges(
  const std::vector<BoundaryVertex>& others, const GluedIndex& index, std::size_t n, bool join)
{
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& b : others)
    if (const std::uint32_t next = join ? b.JoinNext : b.SplitNext; next != NoVertex)
    {
      const std::uint32_t u = index(b.Id), w = index(next);
      edges.emplace_back(u, w);
      edges.emplace_back(w, u);
    }
  MergeTree::Adjacency adjacency;
  adjacency.Offsets.assign(n + 1, 0);
  for (const auto& e : edges)
    ++adjacency.Offsets[e.first + 1];
  for (std::size_t v = 0; v < n; ++v)
    adjacency.Offsets[v + 1] += adjacency.Offsets[v];
  adjacency.Targets.resize(edges.size());
  std::vector<std::uint32_t> fill(adjacency.Offsets.begin(), adjacency.Offsets.end() - 1);
  for (const auto& e : edges)
    adjacency.Targets[fill[e.first]++] = e.second;
  return adjacency;
}

/// The block's own order merged with the foreign vertices' (both sorted).
VertexOrder GluedOrder(const GridBlock& block, const VertexOrder& order, const BoundaryTrees::KeyOf& key,
  const std::vector<BoundaryVertex>& foreign)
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
} // namespace

ContourTree BlockContourTree::Compute(const GridBlock& block, const VertexOrder& order,
  const BoundaryTrees::KeyOf& key, const BoundaryTrees::ValueOf& value, const std::vector<BoundaryVertex>& others,
  const std::vector<std::uint8_t>& counted, std::vector<double>& supernodeValues)
{
  const std::vector<BoundaryVertex> foreign = ForeignVertices(block, others);
  const GluedIndex index(block, foreign);
  const std::size_t local = order.Sorted.size(), n = local + foreign.size();
  if (n == 0)
    throw std::invalid_argument("no block holds any vertex");
  const VertexOrder glued = GluedOrder(block, order, key, foreign);
  MergeTree join, split;
  {
    const MergeTree::Adjacency joinEdges = ExtraEdges(others, index, n, true);
    const MergeTree::Adjacency splitEdges = ExtraEdges(others, index, n, false);
    std::unique_ptr<GridTopology> grid;
    if (!block.Empty())
      grid = std::make_unique<GridTopology>(block.Dims[0], block.Dims[1], block.Dims[2]);
    tbb::parallel_invoke([&] { join = MergeTree::Compute(MergeTree::Kind::Join, grid.get(), glued, joinEdges); },
      [&] { split = MergeTree::Compute(MergeTree::Kind::Split, grid.get(), glued, splitEdges); });
  }
  ContourTree tree = ContourTree::Reduce(ContourTree::Merge(std::move(join), std::move(split)), glued);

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
