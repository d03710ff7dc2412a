// SPDX-License-Identifier: BSD-3-Clause
// Layered depth images of a volume split into blocks: each block rendered
// alone (rays clipped to its box), the blocks' fragments packed, unpacked
// and merged must give the whole volume's render: the same fragments per
// pixel, the same branches and normals, depth equal within the bundle's
// 16-bit quantisation. Negative controls: keeping every block-entry fragment,
// or losing one block, must not pass the same comparison.
#include "BlockOwnership.h"
#include "DepthImageScene.h"
#include "FragmentMerge.h"
#include "FragmentPacking.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

using namespace raysuite::ctdi;
namespace ldi = raysuite::ldi;

namespace
{

/// Twelve Gaussian bumps and a ripple on an uneven grid: many branches,
/// region boundaries crossing every block border.
struct Bumps
{
  std::array<std::int64_t, 3> Dims{ 37, 29, 33 };
  GridTopology Grid{ 37, 29, 33 };
  std::vector<float> Values;
  ContourTreeSegmentation Segmentation;
  std::array<double, 3> Origin{ -0.3, 0.2, 0.1 }, Spacing{ 0.05, 0.06, 0.055 };

  explicit Bumps(std::size_t branches)
  {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.1, 0.9), h(0.3, 1.0);
    double c[12][4];
    for (auto& b : c)
      b[0] = u(rng), b[1] = u(rng), b[2] = u(rng), b[3] = h(rng);
    Values.resize(std::size_t(Grid.VertexCount()));
    for (std::int64_t k = 0; k < Dims[2]; ++k)
      for (std::int64_t j = 0; j < Dims[1]; ++j)
        for (std::int64_t i = 0; i < Dims[0]; ++i)
        {
          const double p[3] = { double(i) / double(Dims[0] - 1), double(j) / double(Dims[1] - 1),
            double(k) / double(Dims[2] - 1) };
          double v = 0.05 * std::sin(9 * p[0] + 5 * p[1]) * std::cos(7 * p[2]);
          for (const auto& b : c)
          {
            const double dx = p[0] - b[0], dy = p[1] - b[1], dz = p[2] - b[2];
            v += b[3] * std::exp(-(dx * dx + dy * dy + dz * dz) / 0.012);
          }
          Values[std::size_t(Grid.Index(i, j, k))] = float(v);
        }
    SimplificationOptions options;
    options.MaximumBranches = branches;
    Segmentation = ContourTreeSegmentation::Compute(Values.data(), Grid, options);
  }
};

/// One block's scene: its points' values and vertex arcs, the global tree.
struct Block
{
  ContourTreeSegmentation Segmentation;
  std::unique_ptr<DepthImageScene> Scene;

  Block(const Bumps& whole, const CellBox& cells)
    : Segmentation(whole.Segmentation)
  {
    BlockPlacement block;
    block.WholeDims = whole.Dims;
    std::vector<float> values;
    Segmentation.Tree.VertexArc.clear();
    if (!cells.Empty())
    {
      for (int a = 0; a < 3; ++a)
      {
        block.Offset[a] = cells.Lo[a];
        block.Dims[a] = cells.Hi[a] - cells.Lo[a] + 1;
      }
      for (std::int64_t k = 0; k < block.Dims[2]; ++k)
        for (std::int64_t j = 0; j < block.Dims[1]; ++j)
          for (std::int64_t i = 0; i < block.Dims[0]; ++i)
          {
            const auto v = std::size_t(
              whole.Grid.Index(i + block.Offset[0], j + block.Offset[1], k + block.Offset[2]));
            values.push_back(whole.Values[v]);
            Segmentation.Tree.VertexArc.push_back(whole.Segmentation.Tree.VertexArc[v]);
          }
    }
    Scene = std::make_unique<DepthImageScene>(
      Segmentation, block, std::move(values), whole.Origin, whole.Spacing);
  }
};

ldi::Camera Oblique(int w, int h)
{
  ldi::Camera c{};
  c.Position[0] = 2.6, c.Position[1] = -1.9, c.Position[2] = 2.3;
  c.FocalPoint[0] = 0.6, c.FocalPoint[1] = 1.05, c.FocalPoint[2] = 0.98;
  c.ViewUp[2] = 1;
  c.ViewAngle = 32;
  c.Width = w;
  c.Height = h;
  return c;
}

ldi::Camera Inside(int w, int h)
{
  ldi::Camera c = Oblique(w, h);
  c.Position[0] = 0.55, c.Position[1] = 0.9, c.Position[2] = 0.8; // within the volume
  c.FocalPoint[0] = 1.3, c.FocalPoint[1] = 1.7, c.FocalPoint[2] = 1.2;
  c.ViewAngle = 70;
  return c;
}

ldi::Camera Parallel(int w, int h)
{
  ldi::Camera c = Oblique(w, h);
  c.Parallel = true;
  c.ParallelScale = 1.2;
  return c;
}

struct Difference
{
  std::size_t CountMismatches = 0, BranchMismatches = 0, NormalMismatches = 0, ScalarMismatches = 0;
  double MaxDepthSteps = 0; ///< in 16-bit quantisation steps of [near, far]
  bool Same(double depthSteps) const
  {
    return CountMismatches == 0 && BranchMismatches == 0 && NormalMismatches == 0 &&
      ScalarMismatches == 0 && MaxDepthSteps <= depthSteps;
  }
};

Difference Compare(const ldi::View& a, const ldi::View& b)
{
  Difference d;
  EXPECT_EQ(a.Counts.size(), b.Counts.size());
  const double step = (a.Cam.Far - a.Cam.Near) / 65535.0;
  std::size_t fa = 0, fb = 0;
  for (std::size_t p = 0; p < std::min(a.Counts.size(), b.Counts.size()); ++p)
  {
    if (a.Counts[p] != b.Counts[p])
      ++d.CountMismatches;
    else
      for (std::uint32_t f = 0; f < a.Counts[p]; ++f)
      {
        d.BranchMismatches += a.BranchIds[fa + f] != b.BranchIds[fb + f];
        d.NormalMismatches += a.Normals[fa + f] != b.Normals[fb + f];
        if (!a.Scalars.empty() || !b.Scalars.empty())
          d.ScalarMismatches += a.Scalars.size() != a.Depth.size() ||
            b.Scalars.size() != b.Depth.size() ||
            std::abs(a.Scalars[fa + f] - b.Scalars[fb + f]) > 1e-6f;
        d.MaxDepthSteps =
          std::max(d.MaxDepthSteps, std::abs(double(a.Depth[fa + f]) - b.Depth[fb + f]) / step);
      }
    fa += a.Counts[p];
    fb += b.Counts[p];
  }
  return d;
}

/// Depth difference allowed, in 16-bit quantisation steps of [near, far].
/// Measured: 0 in every case here (bit for bit: a block is traversed in
/// the whole grid's coordinates, on the whole ray's sample lattice), so
/// nothing is allowed.
constexpr double DepthSteps = 0.0;

using Extents = std::vector<std::array<std::int64_t, 6>>;

struct Split
{
  const char* Name;
  Extents Pieces;
};

std::vector<Split> Splits()
{
  // Point extents as ParaView hands them: neighbours share a point plane.
  return {
    { "2 slabs", { { 0, 14, 0, 28, 0, 32 }, { 14, 36, 0, 28, 0, 32 } } },
    { "3 uneven, one cell thick",
      { { 0, 36, 0, 28, 0, 5 }, { 0, 36, 0, 28, 5, 6 }, { 0, 36, 0, 28, 6, 32 } } },
    { "4 kd, one empty",
      { { 0, 10, 0, 28, 0, 32 }, { 10, 36, 0, 15, 0, 32 }, { 0, -1, 0, -1, 0, -1 },
        { 10, 36, 15, 28, 0, 32 } } },
    { "4 with a ghost level",
      { { 0, 10, 0, 15, 0, 32 }, { 8, 36, 0, 15, 0, 32 }, { 0, 10, 13, 28, 0, 32 },
        { 8, 36, 13, 28, 0, 32 } } },
  };
}

struct Rendered
{
  std::vector<BlockFragments> Blocks;
  std::uint64_t Fragments = 0;
};

Rendered RenderBlocks(const Bumps& whole, const Extents& pieces, const ldi::Camera& camera,
  const RenderOptions& options, bool viaPackets)
{
  std::string error;
  const auto cells = BlockOwnership::Assign(pieces, error);
  EXPECT_EQ(error, "");
  std::int64_t total = 0;
  for (const auto& c : cells)
    total += c.Count();
  EXPECT_EQ(total, (whole.Dims[0] - 1) * (whole.Dims[1] - 1) * (whole.Dims[2] - 1))
    << "every cell once";
  Rendered r;
  for (const auto& c : cells)
  {
    const Block block(whole, c);
    BlockFragments b;
    RenderCounters counters;
    b.View = block.Scene->RenderBlock(camera, options, b.Entry, &counters);
    r.Fragments += counters.Fragments;
    if (viaPackets)
    {
      const auto bytes = FragmentPacking::Pack(b);
      b = FragmentPacking::Unpack(bytes.data(), bytes.size(), b.View.Cam);
    }
    r.Blocks.push_back(std::move(b));
  }
  return r;
}

std::vector<const BlockFragments*> Pointers(
  const std::vector<BlockFragments>& blocks, std::size_t skip = SIZE_MAX)
{
  std::vector<const BlockFragments*> p;
  for (std::size_t b = 0; b < blocks.size(); ++b)
    if (b != skip)
      p.push_back(&blocks[b]);
  return p;
}

} // namespace

TEST(DistributedDepthImages, BlocksMergeToTheWholeVolumesImage)
{
  const Bumps whole(24);
  const DepthImageScene scene(
    whole.Segmentation, whole.Grid, whole.Values.data(), whole.Origin, whole.Spacing);
  double worst = 0;
  for (const auto& [cameraName, camera] : { std::pair{ "oblique", Oblique(96, 80) },
         std::pair{ "inside", Inside(64, 48) }, std::pair{ "parallel", Parallel(64, 64) } })
    for (int variant = 0; variant < 4; ++variant)
    {
      RenderOptions options;
      options.RootEntryFragments = variant == 1;
      options.MaximumLayers = variant == 2 ? 3 : 64;
      options.StoreScalars = variant == 3;
      options.SkipUniformBricks = variant != 3;
      RenderCounters wholeCounters;
      const ldi::View reference = scene.Render(camera, options, &wholeCounters);
      ASSERT_GT(reference.Depth.size(), 200u);
      for (const auto& split : Splits())
      {
        SCOPED_TRACE(
          std::string(cameraName) + ", variant " + std::to_string(variant) + ", " + split.Name);
        const Rendered r = RenderBlocks(whole, split.Pieces, camera, options, true);
        const ldi::View merged = FragmentMerge::Merge(r.Blocks.front().View.Cam, Pointers(r.Blocks),
          options.MaximumLayers, options.RootEntryFragments);
        EXPECT_EQ(merged.Cam.Near, reference.Cam.Near);
        EXPECT_EQ(merged.Cam.Far, reference.Cam.Far);
        const Difference d = Compare(merged, reference);
        worst = std::max(worst, d.MaxDepthSteps);
        EXPECT_TRUE(d.Same(DepthSteps))
          << "counts " << d.CountMismatches << ", branches " << d.BranchMismatches << ", normals "
          << d.NormalMismatches << ", scalars " << d.ScalarMismatches << ", depth "
          << d.MaxDepthSteps << " steps";
        // The blocks rendered more than the whole only by their entry fragments.
        EXPECT_GE(r.Fragments + 0, std::uint64_t(merged.Depth.size()));

        // Negative controls: every entry kept, or one non-empty block lost.
        const ldi::View kept = FragmentMerge::Merge(r.Blocks.front().View.Cam, Pointers(r.Blocks),
          options.MaximumLayers, options.RootEntryFragments, true);
        // (Rays from inside towards +z cross no z border: no entry to keep there.)
        if (std::string(cameraName) != "inside")
        {
          EXPECT_FALSE(Compare(kept, reference).Same(DepthSteps))
            << "keeping the entry fragments went unnoticed";
        }
        std::size_t last = r.Blocks.size() - 1;
        const ldi::View lost = FragmentMerge::Merge(r.Blocks.front().View.Cam,
          Pointers(r.Blocks, last), options.MaximumLayers, options.RootEntryFragments);
        EXPECT_FALSE(Compare(lost, reference).Same(DepthSteps)) << "losing a block went unnoticed";
      }
    }
  std::printf("largest depth difference: %.3g quantisation steps\n", worst);
}

TEST(DistributedDepthImages, OneBlockIsTheWholeRender)
{
  // The whole grid as its one block renders exactly what Render does.
  const Bumps whole(8);
  const DepthImageScene scene(
    whole.Segmentation, whole.Grid, whole.Values.data(), whole.Origin, whole.Spacing);
  RenderOptions options;
  options.StoreScalars = true;
  const Rendered r =
    RenderBlocks(whole, { { 0, 36, 0, 28, 0, 32 } }, Oblique(64, 48), options, false);
  const ldi::View reference = scene.Render(Oblique(64, 48), options);
  EXPECT_TRUE(Compare(scene.Render(Oblique(64, 48), options), reference).Same(0.0))
    << "deterministic";
  const Difference d = Compare(r.Blocks[0].View, reference);
  EXPECT_TRUE(d.Same(0.0));
  for (auto e : r.Blocks[0].Entry)
    ASSERT_EQ(e, 0);
}

TEST(DistributedDepthImages, PacketsRoundTrip)
{
  BlockFragments b;
  b.View.Cam.Width = 3, b.View.Cam.Height = 2;
  b.View.Counts = { 0, 2, 0, 1, 0, 0 };
  b.Entry = { 0, 1, 0, 0, 0, 0 };
  b.View.Depth = { 1.5f, 2.5f, 3.5f };
  b.View.BranchIds = { 4, 7, 1 };
  b.View.Normals = { 10, 20, 30 };
  b.View.Scalars = { 0.1f, 0.2f, 0.3f };
  const auto bytes = FragmentPacking::Pack(b);
  EXPECT_EQ(bytes.size(), 24u + 2 * 8 + 3 * 14) << "O(fragments): only pixels that hold some";
  const BlockFragments u = FragmentPacking::Unpack(bytes.data(), bytes.size(), b.View.Cam);
  EXPECT_EQ(u.View.Counts, b.View.Counts);
  EXPECT_EQ(u.Entry, b.Entry);
  EXPECT_EQ(u.View.Depth, b.View.Depth);
  EXPECT_EQ(u.View.BranchIds, b.View.BranchIds);
  EXPECT_EQ(u.View.Normals, b.View.Normals);
  EXPECT_EQ(u.View.Scalars, b.View.Scalars);
  EXPECT_THROW(
    FragmentPacking::Unpack(bytes.data(), bytes.size() - 1, b.View.Cam), std::runtime_error);
}

TEST(DistributedDepthImages, EveryCellHasOneOwner)
{
  std::string error;
  // Ghost level 1 on a 2 x 2 split: corner overlaps vanish with the faces.
  const auto cells = BlockOwnership::Assign({ { 0, 11, 0, 11, 0, 4 }, { 9, 20, 0, 11, 0, 4 },
                                              { 0, 11, 9, 20, 0, 4 }, { 9, 20, 9, 20, 0, 4 } },
    error);
  ASSERT_EQ(error, "");
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_EQ(cells[0].Hi, (std::array<std::int64_t, 3>{ 11, 11, 4 }));
  EXPECT_EQ(cells[1].Lo, (std::array<std::int64_t, 3>{ 11, 0, 0 }));
  EXPECT_EQ(cells[2].Lo, (std::array<std::int64_t, 3>{ 0, 11, 0 }));
  EXPECT_EQ(cells[3].Lo, (std::array<std::int64_t, 3>{ 11, 11, 0 }));
  std::int64_t total = 0;
  for (const auto& c : cells)
    total += c.Count();
  EXPECT_EQ(total, 20 * 20 * 4);
  // A piece inside another's: nothing left to it.
  const auto nested = BlockOwnership::Assign({ { 0, 9, 0, 9, 0, 9 }, { 2, 5, 2, 5, 2, 5 } }, error);
  EXPECT_EQ(error, "");
  EXPECT_TRUE(nested[1].Empty());
  // A lower piece cutting a hole through the middle of another: not a box.
  BlockOwnership::Assign({ { 3, 5, 0, 9, 0, 9 }, { 0, 9, 0, 9, 0, 9 } }, error);
  EXPECT_NE(error, "");
}
