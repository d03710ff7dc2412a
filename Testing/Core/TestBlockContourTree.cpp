// SPDX-License-Identifier: BSD-3-Clause
// The distributed contour tree (boundary trees glued per block) against the
// one-rank tree of the whole field, itself checked against brute force in
// TestContourTree.cpp: same supernodes, superarcs, arc volumes, branches and
// every vertex's arc, with the blocks run as threads that exchange like ranks.
#include "ContourTreeSegmentation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <condition_variable>
#include <functional>
#include <limits>
#include <mutex>
#include <random>
#include <thread>

using namespace raysuite::ctdi;

namespace
{

/// Ranks as threads: each collective waits for all, like MPI's.
class ThreadExchange
{
public:
  explicit ThreadExchange(int ranks)
    : Ranks(ranks)
    , Flags(std::size_t(ranks))
    , Blocks(std::size_t(ranks))
    , Boundaries(std::size_t(ranks))
    , Sums(std::size_t(ranks))
  {
  }

  class RankView : public BlockExchange
  {
  public:
    RankView(ThreadExchange& all, int rank)
      : All(all)
      , Me(rank)
    {
    }
    bool AllSucceeded(bool mine) override
    {
      All.Flags[std::size_t(Me)] = mine;
      All.Wait();
      bool all = true;
      for (bool f : All.Flags)
        all = all && f;
      All.Wait();
      return all;
    }
    std::vector<GridBlock> AllBlocks(const GridBlock& mine) override
    {
      All.Blocks[std::size_t(Me)] = mine;
      All.Wait();
      std::vector<GridBlock> out = All.Blocks;
      All.Wait();
      return out;
    }
    std::vector<BoundaryVertex> OthersBoundaries(const std::vector<BoundaryVertex>& mine) override
    {
      All.Boundaries[std::size_t(Me)] = mine;
      All.Wait();
      std::vector<BoundaryVertex> out;
      for (int r = 0; r < All.Ranks; ++r)
        if (r != Me && !DropOthers)
          out.insert(out.end(), All.Boundaries[std::size_t(r)].begin(),
            All.Boundaries[std::size_t(r)].end());
      All.Wait();
      return out;
    }
    void Sum(std::vector<std::uint64_t>& values) override
    {
      All.Sums[std::size_t(Me)] = values;
      All.Wait();
      std::vector<std::uint64_t> total(values.size(), 0);
      for (const auto& v : All.Sums)
        for (std::size_t i = 0; i < total.size() && i < v.size(); ++i)
          total[i] += v[i];
      All.Wait();
      values = total;
    }
    int Rank() const override { return Me; }
    bool DropOthers = false; ///< negative control: glue nothing

  private:
    ThreadExchange& All;
    int Me;
  };

  void Wait()
  {
    std::unique_lock<std::mutex> lock(Mutex);
    const std::size_t generation = Generation;
    if (++Arrived == Ranks)
    {
      Arrived = 0;
      ++Generation;
      Changed.notify_all();
    }
    else
      Changed.wait(lock, [&] { return Generation != generation; });
  }

  int Ranks;
  std::vector<bool> Flags;
  std::vector<GridBlock> Blocks;
  std::vector<std::vector<BoundaryVertex>> Boundaries;
  std::vector<std::vector<std::uint64_t>> Sums;

private:
  std::mutex Mutex;
  std::condition_variable Changed;
  int Arrived = 0;
  std::size_t Generation = 0;
};

/// Point extents [x0,x1,y0,y1,z0,z1] of the blocks.
using Extents = std::vector<std::array<int, 6>>;

/// Blocks cut at the given x (and y) planes, neighbours sharing the plane,
/// as ParaView's image pieces do.
Extents Slabs(
  const std::array<int, 3>& dims, const std::vector<int>& xCuts, const std::vector<int>& yCuts = {})
{
  Extents out;
  std::vector<int> xs = { 0 }, ys = { 0 };
  xs.insert(xs.end(), xCuts.begin(), xCuts.end());
  xs.push_back(dims[0] - 1);
  ys.insert(ys.end(), yCuts.begin(), yCuts.end());
  ys.push_back(dims[1] - 1);
  for (std::size_t j = 0; j + 1 < ys.size(); ++j)
    for (std::size_t i = 0; i + 1 < xs.size(); ++i)
      out.push_back({ xs[i], xs[i + 1], ys[j], ys[j + 1], 0, dims[2] - 1 });
  return out;
}

template <typename T>
std::vector<T> BlockValues(
  const std::vector<T>& whole, const std::array<int, 3>& dims, const std::array<int, 6>& e)
{
  std::vector<T> out;
  for (int z = e[4]; z <= e[5]; ++z)
    for (int y = e[2]; y <= e[3]; ++y)
      for (int x = e[0]; x <= e[1]; ++x)
        out.push_back(whole[std::size_t(x + dims[0] * (y + dims[1] * z))]);
  return out;
}

struct BlockRun
{
  std::vector<ContourTreeSegmentation> Ranks;
  std::vector<GridBlock> Blocks;
  std::vector<std::string> Errors;
};

SimplificationOptions FiveBranches()
{
  SimplificationOptions options;
  options.MaximumBranches = 5;
  return options;
}

template <typename T>
BlockRun RunBlocks(const std::vector<T>& whole, const std::array<int, 3>& dims,
  const Extents& extents, bool dropOthers = false,
  const SimplificationOptions& options = FiveBranches())
{
  const int n = int(extents.size());
  ThreadExchange exchange(n);
  BlockRun run;
  run.Ranks.resize(std::size_t(n));
  run.Errors.resize(std::size_t(n));
  const int wholeExtent[6] = { 0, dims[0] - 1, 0, dims[1] - 1, 0, dims[2] - 1 };
  for (const auto& e : extents)
    run.Blocks.push_back(GridBlock::FromExtents(wholeExtent, e.data()));
  std::vector<std::thread> threads;
  for (int r = 0; r < n; ++r)
    threads.emplace_back(
      [&, r]
      {
        ThreadExchange::RankView me(exchange, r);
        me.DropOthers = dropOthers;
        const std::vector<T> values = run.Blocks[std::size_t(r)].Empty()
          ? std::vector<T>()
          : BlockValues(whole, dims, extents[std::size_t(r)]);
        try
        {
          run.Ranks[std::size_t(r)] = ContourTreeSegmentation::ComputeBlock(
            values.data(), run.Blocks[std::size_t(r)], me, options);
        }
        catch (const std::exception& e)
        {
          run.Errors[std::size_t(r)] = e.what();
        }
      });
  for (auto& t : threads)
    t.join();
  return run;
}

/// Every rank's tree, branches and vertex arcs equal the one-rank ones.
/// Returns the number of differences (0 when equal) so negative controls
/// can assert there are some.
template <typename T>
std::size_t Differences(const std::vector<T>& whole, const std::array<int, 3>& dims,
  const BlockRun& run, const SimplificationOptions& options = FiveBranches())
{
  const GridTopology grid(dims[0], dims[1], dims[2]);
  const auto one = ContourTreeSegmentation::Compute(whole.data(), grid, options);
  std::size_t differences = 0;
  for (std::size_t r = 0; r < run.Ranks.size(); ++r)
  {
    const auto& s = run.Ranks[r];
    EXPECT_TRUE(run.Errors[r].empty()) << run.Errors[r];
    differences += s.Tree.Supernodes != one.Tree.Supernodes;
    differences += s.SupernodeValues != one.SupernodeValues;
    if (s.Tree.Superarcs.size() != one.Tree.Superarcs.size())
      ++differences;
    else
      for (std::size_t a = 0; a < s.Tree.Superarcs.size(); ++a)
      {
        const auto &x = s.Tree.Superarcs[a], &y = one.Tree.Superarcs[a];
        differences += x.Low != y.Low || x.High != y.High || x.Interior != y.Interior;
      }
    differences += s.Simplification.Representative != one.Simplification.Representative;
    const auto& block = run.Blocks[r];
    for (std::uint32_t v = 0; v < block.VertexCount() && differences == 0; ++v)
    {
      const std::uint32_t g = block.GlobalId(v);
      differences += s.Tree.VertexArc[v] != one.Tree.VertexArc[g];
      differences += s.SimplifiedBranch(v) != one.SimplifiedBranch(g);
    }
  }
  return differences;
}

std::vector<float> Noise(const std::array<int, 3>& dims, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  auto v = std::vector<float>(std::size_t(dims[0]) * dims[1] * dims[2]);
  for (auto& x : v)
    x = u(rng);
  return v;
}

template <typename F>
std::vector<float> Field(const std::array<int, 3>& dims, F&& f)
{
  std::vector<float> v;
  for (int z = 0; z < dims[2]; ++z)
    for (int y = 0; y < dims[1]; ++y)
      for (int x = 0; x < dims[0]; ++x)
        v.push_back(float(f(x, y, z)));
  return v;
}

const std::array<int, 3> Dims{ { 17, 13, 11 } };

/// 1, 2, 3 and 4 ranks: slabs, uneven slabs, and a 2 x 2 split.
std::vector<Extents> Splits(const std::array<int, 3>& dims)
{
  return { Slabs(dims, {}), Slabs(dims, { dims[0] / 2 }), Slabs(dims, { 1, dims[0] - 5 }),
    Slabs(dims, { dims[0] / 3 }, { dims[1] / 2 }), Slabs(dims, { 5, 6, 12 }) };
}

template <typename T>
void ExpectSameOnEverySplit(const std::vector<T>& whole, const std::array<int, 3>& dims)
{
  for (const auto& extents : Splits(dims))
    EXPECT_EQ(Differences(whole, dims, RunBlocks(whole, dims, extents)), 0u)
      << extents.size() << " ranks";
}

} // namespace

TEST(BlockContourTree, NoiseOnOneToFourRanks)
{
  ExpectSameOnEverySplit(Noise(Dims, 1), Dims);
}

TEST(BlockContourTree, Uint8WithMassiveTies)
{
  std::mt19937 rng(7);
  auto v = std::vector<std::uint8_t>(std::size_t(Dims[0]) * Dims[1] * Dims[2]);
  for (auto& x : v)
    x = std::uint8_t(rng() % 3);
  ExpectSameOnEverySplit(v, Dims);
}

TEST(BlockContourTree, Checkerboard)
{
  ExpectSameOnEverySplit(Field(Dims, [](int x, int y, int z) { return (x + y + z) % 2; }), Dims);
}

TEST(BlockContourTree, ConstantField)
{
  ExpectSameOnEverySplit(std::vector<double>(std::size_t(Dims[0]) * Dims[1] * Dims[2], 2.5), Dims);
}

TEST(BlockContourTree, TwoDimensionalImage)
{
  const std::array<int, 3> flat{ { 23, 19, 1 } };
  ExpectSameOnEverySplit(Noise(flat, 3), flat);
}

TEST(BlockContourTree, PlateauAcrossTheBorder)
{
  // Flat over x in [5, 11] (the 2-rank cut is at 8), noise elsewhere.
  const auto noise = Noise(Dims, 4);
  const auto v = Field(Dims,
    [&](int x, int y, int z)
    { return x >= 5 && x <= 11 ? 0.5f : noise[std::size_t(x + Dims[0] * (y + Dims[1] * z))]; });
  ExpectSameOnEverySplit(v, Dims);
}

TEST(BlockContourTree, CriticalPointsExactlyOnTheBorder)
{
  // A maximum, a minimum and a saddle on the plane x = 8 (the 2-rank cut).
  const double c = 8, cy = 6, cz = 5;
  auto d2 = [&](int x, int y, int z)
  { return (x - c) * (x - c) + (y - cy) * (y - cy) + (z - cz) * (z - cz); };
  ExpectSameOnEverySplit(Field(Dims, [&](int x, int y, int z) { return -d2(x, y, z); }), Dims);
  ExpectSameOnEverySplit(Field(Dims, [&](int x, int y, int z) { return d2(x, y, z); }), Dims);
  ExpectSameOnEverySplit(Field(Dims,
                           [&](int x, int y, int z) {
                             return (y - cy) * (y - cy) + (z - cz) * (z - cz) - (x - c) * (x - c);
                           }),
    Dims);
  // Two maxima left and right of the border joined by a saddle on it.
  ExpectSameOnEverySplit(Field(Dims,
                           [&](int x, int y, int z) {
                             return std::cos(0.6 * (x - c)) *
                               std::exp(-0.1 * ((y - cy) * (y - cy) + (z - cz) * (z - cz)));
                           }),
    Dims);
}

TEST(BlockContourTree, OneLayerBlockUnevenAndEmptyPieces)
{
  const auto v = Noise(Dims, 5);
  const int last = Dims[0] - 1;
  // A block that is one plane of vertices between two others.
  EXPECT_EQ(Differences(v, Dims,
              RunBlocks(v, Dims,
                { { 0, 6, 0, 12, 0, 10 }, { 6, 6, 0, 12, 0, 10 }, { 6, last, 0, 12, 0, 10 } })),
    0u);
  // An empty piece first and last, and a block holding almost everything.
  EXPECT_EQ(Differences(v, Dims,
              RunBlocks(v, Dims,
                { { 0, -1, 0, -1, 0, -1 }, { 0, 1, 0, 12, 0, 10 }, { 1, last, 0, 12, 0, 10 },
                  { 0, -1, 0, -1, 0, -1 } })),
    0u);
  // Pieces overlapping by more than a layer (ghost levels): shared vertices count once.
  EXPECT_EQ(Differences(
              v, Dims, RunBlocks(v, Dims, { { 0, 10, 0, 12, 0, 10 }, { 6, last, 0, 12, 0, 10 } })),
    0u);
}

TEST(BlockContourTree, SimplificationByPersistenceVolumeAndRange)
{
  // The branches are decomposed and simplified on the global tree: every
  // rule keeps what one rank keeps.
  const auto v = Noise(Dims, 8);
  SimplificationOptions persistence, volume, range;
  persistence.PersistenceThreshold = 0.3;
  persistence.PersistenceIsRelative = true;
  volume.SortBy = SimplificationOptions::Measure::Volume;
  volume.VolumeThreshold = 20;
  range.SelectRange = true;
  range.RangeLow = 0.2;
  range.RangeHigh = 0.6;
  for (const auto& options : { persistence, volume, range })
    EXPECT_EQ(
      Differences(v, Dims, RunBlocks(v, Dims, Slabs(Dims, { 5 }, { 6 }), false, options), options),
      0u);
}

TEST(BlockContourTree, GluingIsWhatMakesItRight)
{
  // Negative control: each block's own tree without the others' boundary
  // trees is not the global tree.
  const auto v = Noise(Dims, 1);
  EXPECT_GT(Differences(v, Dims, RunBlocks(v, Dims, Slabs(Dims, { 8 }), true)), 0u);
}

TEST(BlockContourTree, NonFiniteValuesFailOnEveryRank)
{
  auto v = Noise(Dims, 6);
  v[std::size_t(15 + Dims[0] * (3 + Dims[1] * 2))] = std::numeric_limits<float>::quiet_NaN();
  const BlockRun run = RunBlocks(v, Dims, Slabs(Dims, { 4, 8, 12 }));
  ASSERT_EQ(run.Errors.size(), 4u);
  EXPECT_NE(run.Errors[3].find("NaN"), std::string::npos) << run.Errors[3];
  for (int r = 0; r < 3; ++r)
    EXPECT_NE(run.Errors[std::size_t(r)].find("another rank"), std::string::npos)
      << run.Errors[std::size_t(r)];
}

TEST(BlockContourTree, BoundaryTreesAreSmall)
{
  // What a rank sends is its boundary and critical vertices, not its block.
  const std::array<int, 3> dims{ { 40, 40, 40 } };
  const int whole[6] = { 0, 39, 0, 39, 0, 39 }, piece[6] = { 0, 19, 0, 39, 0, 39 };
  const auto field =
    Field(dims, [](int x, int y, int z) { return std::sin(0.3 * x) + std::cos(0.2 * y) * z; });
  const auto values = BlockValues(field, dims, { 0, 19, 0, 39, 0, 39 });
  const GridBlock block = GridBlock::FromExtents(whole, piece);
  const GridTopology grid(20, 40, 40);
  const auto order = VertexOrder::Compute(values.data(), values.size());
  const auto boundary = BoundaryTrees::Compute(
    block, grid, order,
    [&](std::uint32_t v) { return std::uint64_t(detail::OrderedBits(values[v])); },
    [&](std::uint32_t v) { return double(values[v]); });
  EXPECT_GE(boundary.Vertices.size(), 40u * 40u); // the shared face
  EXPECT_LT(boundary.Vertices.size(), values.size() / 8);
}
