// SPDX-License-Identifier: BSD-3-Clause
#include "ContourTreeSegmentation.h"

#include <tbb/parallel_invoke.h>

namespace raysuite::ctdi
{

void ContourTreeSegmentation::Time(const char* step, std::chrono::steady_clock::time_point& since)
{
  const auto now = std::chrono::steady_clock::now();
  StepSeconds.emplace_back(step, std::chrono::duration<double>(now - since).count());
  since = now;
  const std::clock_t cpu = std::clock();
  StepCpuSeconds.push_back(double(cpu - CpuSince) / CLOCKS_PER_SEC);
  CpuSince = cpu;
}

void ContourTreeSegmentation::BuildTree(
  const GridTopology& grid, VertexOrder&& order, const Progress& progress)
{
  auto since = std::chrono::steady_clock::now();
  if (progress)
    progress(0.2, "join and split trees");
  MergeTree join, split;
  tbb::parallel_invoke([&] { join = MergeTree::Compute(MergeTree::Kind::Join, grid, order); },
    [&] { split = MergeTree::Compute(MergeTree::Kind::Split, grid, order); });
  Time("join and split trees", since);
  if (progress)
    progress(0.5, "merge");
  const std::vector<std::uint32_t> arcs = ContourTree::Merge(std::move(join), std::move(split));
  Time("merge", since);
  if (progress)
    progress(0.7, "superarcs");
  Tree = ContourTree::Reduce(arcs, order);
  Time("superarcs", since);
}

void ContourTreeSegmentation::GlueBlock(const GridBlock& block, VertexOrder&& order,
  const BoundaryTrees::KeyOf& key, const BoundaryTrees::ValueOf& value, BlockExchange& exchange,
  const Progress& progress, std::chrono::steady_clock::time_point& since)
{
  if (progress)
    progress(0.2, "boundary trees");
  const std::vector<GridBlock> blocks = exchange.AllBlocks(block);
  std::vector<GridBlock> otherBlocks = blocks;
  otherBlocks.erase(otherBlocks.begin() + exchange.Rank());
  BoundaryTrees mine;
  if (!block.Empty())
    mine = BoundaryTrees::Compute(block, GridTopology(block.Dims[0], block.Dims[1], block.Dims[2]),
      order, key, value, otherBlocks);
  Time("boundary trees", since);
  const std::vector<BoundaryVertex> others = exchange.OthersBoundaries(mine.Vertices);
  Counters = { std::uint64_t(block.VertexCount()), mine.Vertices.size(), others.size(),
    (mine.Vertices.size() + others.size()) * sizeof(BoundaryVertex) };
  Time("exchange", since);
  if (progress)
    progress(0.5, "glued contour tree");
  // A vertex several blocks hold counts on the first of them only.
  std::vector<std::uint8_t> counted(std::size_t(block.VertexCount()), 1);
  for (int r = 0; r < exchange.Rank(); ++r)
    block.ClearShared(blocks[std::size_t(r)], counted);
  Tree = BlockContourTree::Compute(
    block, std::move(order), key, value, std::move(mine), others, counted, SupernodeValues);
  std::vector<std::uint64_t> interior(Tree.Superarcs.size());
  for (std::size_t a = 0; a < interior.size(); ++a)
    interior[a] = Tree.Superarcs[a].Interior;
  exchange.Sum(interior);
  for (std::size_t a = 0; a < interior.size(); ++a)
    Tree.Superarcs[a].Interior = std::uint32_t(interior[a]);
  ValueMin = SupernodeValues.front();
  ValueMax = SupernodeValues.back();
  Time("glued contour tree", since);
}

void ContourTreeSegmentation::Decompose(
  const SimplificationOptions& options, const Progress& progress)
{
  auto since = std::chrono::steady_clock::now();
  if (progress)
    progress(0.85, "branch decomposition");
  Decomposition = BranchDecomposition::Compute(Tree, SupernodeValues);
  // A supernode's arc: one of its incident superarcs in its own branch.
  SupernodeArc.assign(Tree.Supernodes.size(), UINT32_MAX);
  for (std::uint32_t a = 0; a < Tree.Superarcs.size(); ++a)
  {
    const auto& arc = Tree.Superarcs[a];
    for (std::uint32_t node : { arc.Low, arc.High })
      if (SupernodeArc[node] == UINT32_MAX ||
        Decomposition.SuperarcBranch[a] == Decomposition.SupernodeBranch[node])
        SupernodeArc[node] = a;
  }
  for (auto& a : SupernodeArc)
    if (a == UINT32_MAX)
      a = 0; // a single-vertex grid has no superarc
  Time("branch decomposition", since);
  Simplify(options);
  Time("simplification", since);
}

std::vector<BranchSummary> ContourTreeSegmentation::Summaries() const
{
  std::vector<BranchSummary> out;
  out.reserve(Decomposition.Branches.size());
  for (const auto& b : Decomposition.Branches)
    out.push_back({ b.Parent, b.Persistence, b.SubtreeVolume, b.Depth,
      std::min(b.SaddleValue, b.ExtremumValue), std::max(b.SaddleValue, b.ExtremumValue) });
  return out;
}

void ContourTreeSegmentation::Simplify(const SimplificationOptions& options)
{
  Simplification = BranchSimplification::Compute(Summaries(), options, ValueMin, ValueMax);
}

} // namespace raysuite::ctdi
