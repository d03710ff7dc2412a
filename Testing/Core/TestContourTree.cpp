// SPDX-License-Identifier: BSD-3-Clause
// Contour tree, branch decomposition and simplification against brute force:
// for every level, the connected components of the super- and sublevel sets
// (breadth-first search on the grid) must be those of the contour tree.
#include "ContourTreeSegmentation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include <sys/resource.h>

using namespace raysuite::ctdi;

namespace
{

/// Components of the vertices with rank >= r (above) or <= r (below), by
/// breadth-first search on the Freudenthal grid graph.
std::size_t GridComponents(
  const GridTopology& grid, const VertexOrder& order, std::uint32_t r, bool above)
{
  const std::size_t n = order.Rank.size();
  auto inside = [&](std::uint32_t v) { return above ? order.Rank[v] >= r : order.Rank[v] <= r; };
  std::vector<std::uint8_t> seen(n, 0);
  std::size_t components = 0;
  std::vector<std::uint32_t> queue;
  for (std::uint32_t s = 0; s < n; ++s)
  {
    if (!inside(s) || seen[s])
      continue;
    ++components;
    queue.assign(1, s);
    seen[s] = 1;
    while (!queue.empty())
    {
      const std::uint32_t v = queue.back();
      queue.pop_back();
      grid.ForEachNeighbor(v,
        [&](std::uint32_t u)
        {
          if (inside(u) && !seen[u])
          {
            seen[u] = 1;
            queue.push_back(u);
          }
        });
    }
  }
  return components;
}

/// The augmented contour tree's edges rebuilt from supernodes, superarcs and
/// the vertex -> superarc map (interior vertices chained by rank).
std::vector<std::pair<std::uint32_t, std::uint32_t>> AugmentedEdges(
  const ContourTree& tree, const VertexOrder& order)
{
  std::vector<std::vector<std::uint32_t>> interior(tree.Superarcs.size());
  for (std::uint32_t v : order.Sorted)
    if (!(tree.VertexArc[v] & ContourTree::SupernodeFlag))
      interior[tree.VertexArc[v]].push_back(v);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (std::size_t a = 0; a < tree.Superarcs.size(); ++a)
  {
    std::uint32_t previous = tree.Supernodes[tree.Superarcs[a].Low];
    for (std::uint32_t v : interior[a])
    {
      edges.emplace_back(previous, v);
      previous = v;
    }
    edges.emplace_back(previous, tree.Supernodes[tree.Superarcs[a].High]);
    EXPECT_EQ(interior[a].size(), tree.Superarcs[a].Interior);
  }
  return edges;
}

std::size_t TreeComponents(const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges,
  const VertexOrder& order, std::uint32_t r, bool above)
{
  const std::size_t n = order.Rank.size();
  auto inside = [&](std::uint32_t v) { return above ? order.Rank[v] >= r : order.Rank[v] <= r; };
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t x)
  {
    while (parent[x] != x)
      x = parent[x] = parent[parent[x]];
    return x;
  };
  std::size_t components = 0;
  for (std::uint32_t v = 0; v < n; ++v)
    components += inside(v);
  for (const auto& [a, b] : edges)
    if (inside(a) && inside(b) && find(a) != find(b))
    {
      parent[find(a)] = find(b);
      --components;
    }
  return components;
}

template <typename T>
void ExpectMatchesBruteForce(const std::vector<T>& values, const GridTopology& grid)
{
  SimplificationOptions all;
  all.MaximumBranches = 0;
  const auto s = ContourTreeSegmentation::Compute(values.data(), grid, all);
  const VertexOrder order = VertexOrder::Compute(values.data(), values.size());
  const auto edges = AugmentedEdges(s.Tree, order);
  ASSERT_EQ(edges.size() + 1, values.size()) << "a tree on all vertices";
  for (std::uint32_t r = 0; r < values.size(); ++r)
    for (bool above : { true, false })
      ASSERT_EQ(TreeComponents(edges, order, r, above), GridComponents(grid, order, r, above))
        << (above ? "superlevel" : "sublevel") << " set of rank " << r;

  // Branch decomposition: one branch per extremum but one (a leaf, or in
  // 1-D an interior extremum with both arcs on one side), every vertex in
  // one branch, saddles have two arcs on the extremum's side, parents
  // shallower.
  const auto& bd = s.Decomposition;
  std::vector<int> up(s.Tree.Supernodes.size(), 0), down(s.Tree.Supernodes.size(), 0);
  for (const auto& a : s.Tree.Superarcs)
  {
    ++up[a.Low];
    ++down[a.High];
  }
  std::size_t extrema = 0;
  for (std::size_t i = 0; i < up.size(); ++i)
    extrema += up[i] == 0 || down[i] == 0;
  if (values.size() > 1)
  {
    EXPECT_EQ(extrema - 1, bd.Branches.size());
  }
  std::uint64_t volume = 0;
  for (std::size_t b = 0; b < bd.Branches.size(); ++b)
  {
    const auto& br = bd.Branches[b];
    volume += br.Volume;
    EXPECT_GE(br.Persistence, 0.0);
    EXPECT_TRUE(std::isfinite(br.Persistence));
    EXPECT_EQ(br.ExtremumIsMaximum ? up[br.Extremum] : down[br.Extremum], 0) << "branch " << b;
    if (br.Parent == -1)
    {
      EXPECT_EQ(b, 0u) << "the root has id 0";
      continue;
    }
    EXPECT_GE(br.ExtremumIsMaximum ? up[br.Saddle] : down[br.Saddle], 2) << "branch " << b;
    EXPECT_LT(bd.Branches[br.Parent].Depth, br.Depth);
    EXPECT_EQ(bd.SupernodeBranch[br.Saddle], std::uint32_t(br.Parent));
    EXPECT_EQ(br.ExtremumIsMaximum, br.Extremum > br.Saddle);
  }
  EXPECT_EQ(volume, values.size());
}

std::vector<float> Noise(std::size_t n, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  std::vector<float> v(n);
  for (auto& x : v)
    x = u(rng);
  return v;
}

} // namespace

TEST(ContourTree, NoiseMatchesBruteForce)
{
  for (unsigned seed : { 1u, 2u, 3u })
    ExpectMatchesBruteForce(Noise(7 * 6 * 5, seed), GridTopology(7, 6, 5));
}

TEST(ContourTree, PlateausAndTiesMatchBruteForce)
{
  std::mt19937 rng(7);
  std::vector<std::uint8_t> v(8 * 7 * 4);
  for (auto& x : v)
    x = std::uint8_t(rng() % 3); // three values: massive ties
  ExpectMatchesBruteForce(v, GridTopology(8, 7, 4));
}

TEST(ContourTree, CheckerboardSaddlesEverywhere)
{
  const GridTopology grid(7, 7, 5);
  std::vector<double> v(grid.VertexCount());
  for (std::uint32_t i = 0; i < v.size(); ++i)
  {
    std::int64_t x, y, z;
    grid.Coordinates(i, x, y, z);
    v[i] = double((x + y + z) % 2);
  }
  ExpectMatchesBruteForce(v, grid);
}

TEST(ContourTree, FlatGridsAndLines)
{
  ExpectMatchesBruteForce(Noise(11 * 9, 4), GridTopology(11, 9, 1));
  ExpectMatchesBruteForce(Noise(9 * 11, 5), GridTopology(1, 9, 11));
  ExpectMatchesBruteForce(Noise(40, 6), GridTopology(40, 1, 1));
  ExpectMatchesBruteForce(Noise(40, 7), GridTopology(1, 1, 40));
}

TEST(ContourTree, TinyInputs)
{
  ExpectMatchesBruteForce(std::vector<float>{ 1.f }, GridTopology(1, 1, 1));
  ExpectMatchesBruteForce(std::vector<float>{ 2.f, 1.f }, GridTopology(2, 1, 1));
  ExpectMatchesBruteForce(std::vector<std::int16_t>{ -3, 7, -3 }, GridTopology(3, 1, 1));
}

TEST(ContourTree, LineByHand)
{
  // 0 3 1 4 2: minima at vertices 0, 2, 4, maxima at 1 and 3.
  const std::vector<float> v{ 0, 3, 1, 4, 2 };
  const auto s = ContourTreeSegmentation::Compute(v.data(), GridTopology(5, 1, 1), {});
  EXPECT_EQ(s.Tree.Supernodes, (std::vector<std::uint32_t>{ 0, 2, 4, 1, 3 }));
  EXPECT_EQ(s.Tree.Superarcs.size(), 4u);
  ASSERT_EQ(s.Decomposition.Branches.size(), 4u);
  for (const auto& b : s.Decomposition.Branches)
    EXPECT_EQ(
      b.Persistence, std::abs(v[s.Tree.Supernodes[b.Extremum]] - v[s.Tree.Supernodes[b.Saddle]]));
}

TEST(ContourTree, ConstantFieldIsOneBranch)
{
  const std::vector<float> v(6 * 5 * 4, 2.5f);
  const auto s = ContourTreeSegmentation::Compute(v.data(), GridTopology(6, 5, 4), {});
  EXPECT_EQ(s.Tree.Supernodes.size(), 2u);
  ASSERT_EQ(s.Decomposition.Branches.size(), 1u);
  EXPECT_EQ(s.Decomposition.Branches[0].Persistence, 0.0);
  for (std::uint32_t i = 0; i < v.size(); ++i)
    EXPECT_EQ(s.SimplifiedBranch(i), 0u);
}

TEST(ContourTree, NonFiniteValuesAreAnError)
{
  std::vector<double> v(27, 1.0);
  v[3] = std::numeric_limits<double>::quiet_NaN();
  v[9] = std::numeric_limits<double>::infinity();
  try
  {
    ContourTreeSegmentation::Compute(v.data(), GridTopology(3, 3, 3), {});
    FAIL() << "no error";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("2 of 27"), std::string::npos) << e.what();
  }
}

TEST(ContourTree, SegmentationLabelsEveryVertexWithAKeptBranch)
{
  const GridTopology grid(12, 11, 10);
  const auto v = Noise(grid.VertexCount(), 9);
  SimplificationOptions opt;
  opt.MaximumBranches = 16;
  const auto s = ContourTreeSegmentation::Compute(v.data(), grid, opt);
  ASSERT_GT(s.Decomposition.Branches.size(), 16u);
  EXPECT_LE(s.Simplification.KeptCount, 16u);
  std::vector<std::uint64_t> volume(s.Decomposition.Branches.size(), 0);
  for (std::uint32_t i = 0; i < v.size(); ++i)
  {
    const std::uint32_t b = s.SimplifiedBranch(i);
    ASSERT_TRUE(s.Simplification.Kept[b]);
    ++volume[s.UnsimplifiedBranch(i)];
    const auto& arc = s.Tree.Superarcs[s.ArcOf(i)];
    // A vertex's value lies within its arc's range.
    EXPECT_LE(s.SupernodeValues[arc.Low], v[i]);
    EXPECT_GE(s.SupernodeValues[arc.High], v[i]);
  }
  for (std::size_t b = 0; b < volume.size(); ++b)
    EXPECT_EQ(volume[b], s.Decomposition.Branches[b].Volume);
}

namespace
{
// root(0) <- 1 (p 5) <- 3 (p 1, child of 1); root <- 2 (p 5, volume 50)
std::vector<BranchSummary> SmallTree()
{
  return { { -1, 10, 100, 0, 0, 10 }, { 0, 5, 20, 1, 2, 7 }, { 0, 5, 50, 1, 4, 9 },
    { 1, 1, 5, 2, 3, 4 } };
}
} // namespace

TEST(BranchSimplification, MaximumCountKeepsMostPersistentParentsFirst)
{
  SimplificationOptions opt;
  opt.MaximumBranches = 2;
  const auto s = BranchSimplification::Compute(SmallTree(), opt, 0, 10);
  EXPECT_EQ(s.Kept, (std::vector<std::uint8_t>{ 1, 1, 0, 0 })); // tie 1 vs 2: same depth, lower id
  EXPECT_EQ(s.Representative, (std::vector<std::uint32_t>{ 0, 1, 0, 1 }));
  opt.SortBy = SimplificationOptions::Measure::Volume;
  const auto v = BranchSimplification::Compute(SmallTree(), opt, 0, 10);
  EXPECT_EQ(v.Kept, (std::vector<std::uint8_t>{ 1, 0, 1, 0 }));
}

TEST(BranchSimplification, ThresholdsAbsoluteAndRelative)
{
  SimplificationOptions opt;
  opt.MaximumBranches = 0;
  opt.PersistenceThreshold = 2;
  EXPECT_EQ(BranchSimplification::Compute(SmallTree(), opt, 0, 10).Kept,
    (std::vector<std::uint8_t>{ 1, 1, 1, 0 }));
  opt.PersistenceIsRelative = true;
  opt.PersistenceThreshold = 0.6; // of the range 10: 6
  EXPECT_EQ(BranchSimplification::Compute(SmallTree(), opt, 0, 10).Kept,
    (std::vector<std::uint8_t>{ 1, 0, 0, 0 }));
  opt.PersistenceThreshold = 0;
  opt.VolumeThreshold = 30;
  EXPECT_EQ(BranchSimplification::Compute(SmallTree(), opt, 0, 10).Kept,
    (std::vector<std::uint8_t>{ 1, 0, 1, 0 }));
}

TEST(BranchSimplification, DiscardingAParentDiscardsItsChildren)
{
  SimplificationOptions opt;
  opt.MaximumBranches = 0;
  opt.SelectRange = true;
  opt.RangeLow = 3;
  opt.RangeHigh = 3.5; // branch 3 [3,4] and 2 [4,9]? no: 2 starts at 4
  const auto s = BranchSimplification::Compute(SmallTree(), opt, 0, 10);
  // Branch 3 is in range but its parent 1 ([2,7]) is too: both stay.
  EXPECT_EQ(s.Kept, (std::vector<std::uint8_t>{ 1, 1, 0, 1 }));
  opt.RangeLow = opt.RangeHigh = 3.2;
  auto tree = SmallTree();
  tree[1].Low = 5; // parent no longer in range
  const auto t = BranchSimplification::Compute(tree, opt, 0, 10);
  EXPECT_EQ(t.Kept, (std::vector<std::uint8_t>{ 1, 0, 0, 0 }));
  EXPECT_EQ(t.Representative[3], 0u);
}

TEST(BranchSimplification, RejectsBrokenTrees)
{
  auto tree = SmallTree();
  tree[2].Parent = 9;
  EXPECT_THROW(BranchSimplification::Compute(tree, {}, 0, 10), std::invalid_argument);
  tree = SmallTree();
  tree[1].Parent = -1;
  EXPECT_THROW(BranchSimplification::Compute(tree, {}, 0, 10), std::invalid_argument);
}

TEST(ContourTree, NoiseWithMillionsOfCriticalPointsStaysInItsMemoryBudget)
{
  // 128^3 i.i.d. noise: about a quarter of all vertices are critical. The
  // whole segmentation must stay under 150 bytes per vertex at its peak
  // (the field itself included).
  rusage before{};
  getrusage(RUSAGE_SELF, &before);
  const GridTopology grid(128, 128, 128);
  std::vector<float> v = Noise(std::size_t(grid.VertexCount()), 11);
  const auto s = ContourTreeSegmentation::Compute(v.data(), grid, {});
  rusage after{};
  getrusage(RUSAGE_SELF, &after);
  EXPECT_GT(s.Tree.Supernodes.size(), 400000u);
  EXPECT_EQ(s.Simplification.KeptCount, 256u);
  const double bytes = double(after.ru_maxrss - before.ru_maxrss) * 1024.0;
  EXPECT_LT(bytes / double(grid.VertexCount()), 150.0) << "peak grew by " << bytes / 1e6 << " MB";
}
