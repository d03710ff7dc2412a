// SPDX-License-Identifier: BSD-3-Clause
// Layered depth images of a segmentation against analytic crossings: the
// region of a child branch is bounded by the level set of its saddle value,
// so along a ray the fragment entering it sits where the trilinear field
// crosses that value (found by bisection on the exact interpolant).
#include "CounterSums.h"
#include "DepthImageScene.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace raysuite::ctdi;
namespace ldi = raysuite::ldi;

namespace
{

/// Two Gaussian bumps of different heights on an n^3 grid over [0, 1]^3.
struct TwoBumps
{
  int N;
  GridTopology Grid;
  std::vector<float> Values;
  ContourTreeSegmentation Segmentation;
  std::array<double, 3> Origin{ 0, 0, 0 }, Spacing;

  explicit TwoBumps(int n)
    : N(n)
    , Grid(n, n, n)
    , Spacing{ 1.0 / (n - 1), 1.0 / (n - 1), 1.0 / (n - 1) }
  {
    Values.resize(std::size_t(Grid.VertexCount()));
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
        {
          const double p[3] = { i * Spacing[0], j * Spacing[1], k * Spacing[2] };
          Values[Grid.Index(i, j, k)] = float(Field(p));
        }
    SimplificationOptions all;
    all.MaximumBranches = 0;
    Segmentation = ContourTreeSegmentation::Compute(Values.data(), Grid, all);
  }
  static double Bump(const double p[3], double cx, double height)
  {
    const double dx = p[0] - cx, dy = p[1] - 0.5, dz = p[2] - 0.5;
    return height * std::exp(-(dx * dx + dy * dy + dz * dz) / 0.02);
  }
  static double Field(const double p[3]) { return Bump(p, 0.3, 1.0) + Bump(p, 0.7, 0.8); }

  /// The trilinear interpolant of the grid values.
  double Interpolant(const double p[3]) const
  {
    double c[3];
    int i[3];
    for (int a = 0; a < 3; ++a)
    {
      c[a] = std::clamp(p[a] / Spacing[a], 0.0, double(N - 1));
      i[a] = std::min(int(c[a]), N - 2);
      c[a] -= i[a];
    }
    double v = 0;
    for (int corner = 0; corner < 8; ++corner)
    {
      double w = 1;
      for (int a = 0; a < 3; ++a)
        w *= (corner >> a & 1) ? c[a] : 1 - c[a];
      v += w *
        Values[Grid.Index(i[0] + (corner & 1), i[1] + (corner >> 1 & 1), i[2] + (corner >> 2 & 1))];
    }
    return v;
  }
};

ldi::Camera AlongX(int w, int h)
{
  ldi::Camera c{};
  c.Position[0] = -1.0, c.Position[1] = 0.5, c.Position[2] = 0.5;
  c.FocalPoint[0] = 0.5, c.FocalPoint[1] = 0.5, c.FocalPoint[2] = 0.5;
  c.ViewUp[2] = 1;
  c.ViewAngle = 30;
  c.Width = w;
  c.Height = h;
  return c;
}

} // namespace

TEST(LayeredDepthRenderer, FragmentsSitOnTheSaddleLevelSet)
{
  const TwoBumps scene(40);
  const DepthImageScene images(
    scene.Segmentation, scene.Grid, scene.Values.data(), scene.Origin, scene.Spacing);
  // Root (global min to the higher bump) and the lower bump's branch, plus
  // minima on the faces.
  const auto& branches = images.Branches();
  ASSERT_GE(branches.size(), 2u);
  // The lower bump: the branch whose extremum is the largest value but the root's.
  std::size_t child = 0;
  double best = -1;
  for (std::size_t b = 1; b < branches.size(); ++b)
    if (branches[b].ExtremumValue > best)
    {
      best = branches[b].ExtremumValue;
      child = b;
    }
  ASSERT_NEAR(best, 0.8, 0.05);
  const double saddle = branches[child].SaddleValue;

  // One ray along x, off the line through both centres so that it dips
  // below the saddle value between the bumps.
  ldi::Camera camera = AlongX(1, 1);
  camera.Position[1] = camera.FocalPoint[1] = 0.58;
  camera.ViewAngle = 1;
  RenderOptions options;
  options.SubCellStep = 0.01;
  RenderCounters counters;
  const ldi::View view = images.Render(camera, options, &counters);
  ASSERT_EQ(view.Counts.size(), 1u);
  ASSERT_GE(view.Counts[0], 2u) << "into the lower bump's region and out of it";
  // Where the ray enters the lower bump's region (beyond the saddle at x = 0.5).
  double tChild = -1;
  for (std::uint32_t f = 0; f < view.Counts[0]; ++f)
    if (view.BranchIds[f] == child)
      tChild = view.Depth[f];
  ASSERT_GT(tChild, 0) << "no fragment of the lower bump's branch";
  // Bisection on the interpolant along the ray between the saddle (x ~ 0.5) and the bump.
  auto along = [&](double t)
  {
    const double p[3] = { -1.0 + t, 0.58, 0.5 };
    return scene.Interpolant(p) - saddle;
  };
  double a = 1.5, b = 1.7; // x in [0.5, 0.7]
  ASSERT_LT(along(a) * along(b), 0.0);
  for (int i = 0; i < 60; ++i)
  {
    const double m = 0.5 * (a + b);
    ((along(a) < 0) == (along(m) < 0) ? a : b) = m;
  }
  EXPECT_NEAR(tChild, 0.5 * (a + b), 0.02 * scene.Spacing[0] + 1e-4);
  EXPECT_GT(counters.Samples, 0u);
  EXPECT_GT(counters.HomogeneousCells, 0u);
}

TEST(LayeredDepthRenderer, MonotoneFieldHasOneFragmentAndNoSamples)
{
  const GridTopology grid(16, 12, 10);
  std::vector<float> v(std::size_t(grid.VertexCount()));
  for (std::uint32_t i = 0; i < v.size(); ++i)
  {
    std::int64_t x, y, z;
    grid.Coordinates(i, x, y, z);
    v[i] = float(x + 2 * y + 3 * z);
  }
  const auto s = ContourTreeSegmentation::Compute(v.data(), grid, {});
  const DepthImageScene images(s, grid, v.data(), { 0, 0, 0 }, { 1, 1, 1 });
  ASSERT_EQ(images.Branches().size(), 1u);
  ldi::Camera camera = AlongX(32, 24);
  camera.Position[0] = -20, camera.Position[1] = 5.5, camera.Position[2] = 4.5;
  camera.FocalPoint[0] = 7.5, camera.FocalPoint[1] = 5.5, camera.FocalPoint[2] = 4.5;
  RenderCounters counters;
  EXPECT_EQ(images.Render(camera, {}, &counters).Depth.size(), 0u)
    << "entering the root branch is the volume's box, not recorded by default";
  RenderOptions entries;
  entries.RootEntryFragments = true;
  const ldi::View view = images.Render(camera, entries, &counters);
  EXPECT_EQ(counters.Samples, 0u) << "homogeneous cells are never sampled";
  EXPECT_EQ(counters.TreeWalks, 0u);
  EXPECT_GT(counters.RaysHittingVolume, 0u);
  EXPECT_GT(counters.BricksSkipped, 0u);
  for (std::uint32_t c : view.Counts)
    EXPECT_LE(c, 1u);
  EXPECT_EQ(view.Depth.size(), counters.RaysHittingVolume);
  // Bricks skipped or not: the same image.
  entries.SkipUniformBricks = false;
  RenderCounters cellByCell;
  const ldi::View same = images.Render(camera, entries, &cellByCell);
  EXPECT_EQ(cellByCell.BricksSkipped, 0u);
  EXPECT_GT(cellByCell.CellsVisited, counters.CellsVisited);
  EXPECT_EQ(same.Counts, view.Counts);
  EXPECT_EQ(same.BranchIds, view.BranchIds);
  for (std::size_t f = 0; f < view.Depth.size(); ++f)
    EXPECT_NEAR(same.Depth[f], view.Depth[f], 1e-4);
}

TEST(LayeredDepthRenderer, AxisRaysParallelProjectionAndCameraInside)
{
  const TwoBumps scene(24);
  const DepthImageScene images(
    scene.Segmentation, scene.Grid, scene.Values.data(), scene.Origin, scene.Spacing);
  for (int mode = 0; mode < 3; ++mode)
  {
    ldi::Camera camera = AlongX(33, 17);
    if (mode == 1)
    {
      camera.Parallel = true;
      camera.ParallelScale = 0.6;
    }
    if (mode == 2)
      camera.Position[0] = 0.45; // inside the volume, between the bumps
    const ldi::View view = images.Render(camera, {});
    EXPECT_EQ(ldi::FindViewProblem(view, images.Branches().size()), "") << "mode " << mode;
    EXPECT_LT(view.Cam.Near, view.Cam.Far);
    EXPECT_GT(view.Depth.size(), 0u) << "mode " << mode;
    for (float d : view.Depth)
    {
      ASSERT_TRUE(std::isfinite(d));
    }
    if (mode == 2)
    {
      // Inside: a small positive near (a millionth of far), never 0.
      EXPECT_GT(view.Cam.Near, 0.0);
      EXPECT_LE(view.Cam.Near, 1e-6 * view.Cam.Far);
    }
  }
}

TEST(LayeredDepthRenderer, UniformBricksSkippedGiveTheSameImage)
{
  const TwoBumps scene(40);
  const DepthImageScene images(
    scene.Segmentation, scene.Grid, scene.Values.data(), scene.Origin, scene.Spacing);
  RenderOptions skip, cells;
  cells.SkipUniformBricks = false;
  RenderCounters a, b;
  const ldi::View x = images.Render(AlongX(48, 32), skip, &a),
                  y = images.Render(AlongX(48, 32), cells, &b);
  EXPECT_GT(a.BricksSkipped, 0u);
  EXPECT_LT(a.CellsVisited, b.CellsVisited);
  EXPECT_EQ(x.Counts, y.Counts);
  EXPECT_EQ(x.BranchIds, y.BranchIds);
  ASSERT_EQ(x.Depth.size(), y.Depth.size());
  for (std::size_t f = 0; f < x.Depth.size(); ++f)
    EXPECT_NEAR(x.Depth[f], y.Depth[f], 1e-4);
}

TEST(LayeredDepthRenderer, MaximumLayersIsRespected)
{
  const TwoBumps scene(24);
  const DepthImageScene images(
    scene.Segmentation, scene.Grid, scene.Values.data(), scene.Origin, scene.Spacing);
  RenderOptions options;
  options.MaximumLayers = 2;
  const ldi::View view = images.Render(AlongX(16, 16), options);
  for (std::uint32_t c : view.Counts)
    EXPECT_LE(c, 2u);
  options.MaximumLayers = 0;
  EXPECT_THROW(images.Render(AlongX(4, 4), options), std::invalid_argument);
}

// A render sums its threads' counters with operator+=: every counter counts.
TEST(LayeredDepthRenderer, CountersSumEveryCounter)
{
  raysuite::testing::ExpectSumAddsEveryCounter<raysuite::ctdi::RenderCounters>();
}
