// SPDX-License-Identifier: BSD-3-Clause
// The per-tile front-to-back lists of primary rays against brute force:
// every kernel a pixel's ray crosses is in that pixel's list, in front of
// where the ray enters it; and images with the lists equal images with
// Embree's culled traversal.
#include "FluidBlock.h"
#include "FluidSurfaceRayCaster.h"
#include "ScreenTileBins.h"
#include "SurfaceImageRenderer.h"
#include "ViewMatrix.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

using namespace raysuite::fluid;
using raysuite::fluid::testing::View;

namespace
{

// The pixel ray as the renderer casts it: near-plane point and unit direction.
void PixelRay(const std::array<double, 16>& worldToNdc, int w, int h, int i, int j,
  Eigen::Vector3d& o, Eigen::Vector3d& d)
{
  const Eigen::Matrix4d inverse =
    Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(worldToNdc.data()).inverse();
  auto unproject = [&](double x, double y, double z)
  {
    const Eigen::Vector4d p = inverse * Eigen::Vector4d(x, y, z, 1.0);
    return Eigen::Vector3d(p.head<3>() / p(3));
  };
  const double x = 2.0 * (i + 0.5) / w - 1.0, y = 2.0 * (j + 0.5) / h - 1.0;
  o = unproject(x, y, -1.0);
  d = (unproject(x, y, 1.0) - o).normalized();
}

SurfaceKernels Shifted(double by)
{
  SurfaceKernels k = raysuite::fluid::testing::FluidBlock(12);
  for (double& c : k.Center)
    c += by;
  for (double& c : k.SphereCenter)
    c += by;
  return k;
}

// Every crossing of every kernel by every pixel ray is in the pixel's list,
// with a key in front of where the ray enters it (or starts, if inside).
std::size_t ExpectConservative(const FluidSurfaceRayCaster& caster,
  const std::array<double, 16>& worldToNdc, int w, int h, int tile)
{
  ScreenTileBins bins;
  EXPECT_TRUE(bins.Build(caster, worldToNdc.data(), w, h, tile));
  int crossings = 0;
  for (int j = 0; j < h; ++j)
  {
    for (int i = 0; i < w; ++i)
    {
      Eigen::Vector3d o, d;
      PixelRay(worldToNdc, w, h, i, j, o, d);
      const double shift = bins.Shift(o.data());
      for (std::size_t k = 0; k < caster.GetNumberOfKernels(); ++k)
      {
        double p[3], g[9];
        caster.GetKernel(k, p, g);
        const Eigen::Matrix3d gm =
          Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(g);
        const Eigen::Vector3d a = gm * (o - Eigen::Vector3d(p[0], p[1], p[2])), b = gm * d;
        const double slack = b.squaredNorm() - a.cross(b).squaredNorm();
        if (slack < 0.0)
        {
          continue;
        }
        const double t0 = (-a.dot(b) - std::sqrt(slack)) / b.squaredNorm();
        const double t1 = (-a.dot(b) + std::sqrt(slack)) / b.squaredNorm();
        if (t1 < 0.0)
        {
          continue; // behind the near plane
        }
        ++crossings;
        bool found = false;
        for (const ScreenTileBins::Entry* e = bins.Begin(i, j); e != bins.End(i, j) && !found; ++e)
        {
          found = e->Kernel == k && i >= e->X0 && i <= e->X1 && j >= e->Y0 && j <= e->Y1 &&
            double(e->Key) - shift <= std::max(t0, 0.0) + 1e-9 * (1.0 + std::abs(t0));
        }
        EXPECT_TRUE(found) << "kernel " << k << " at pixel " << i << ", " << j;
        if (!found)
        {
          return bins.GetNumberOfStraddling();
        }
      }
    }
  }
  EXPECT_GT(crossings, 1000);
  return bins.GetNumberOfStraddling();
}
} // namespace

TEST(ScreenTileBins, EveryCrossingIsInItsPixelsList)
{
  FluidSurfaceRayCaster caster;
  caster.Build(raysuite::fluid::testing::FluidBlock(12));
  const Eigen::Vector3d target(0.11, 0.11, 0.11);
  for (const bool perspective : { true, false })
  {
    // Tiles that divide the image and tiles that do not.
    ExpectConservative(
      caster, View(Eigen::Vector3d(-0.4, 0.35, 0.6), target, perspective, 40.0 / 30.0), 40, 30, 8);
    ExpectConservative(
      caster, View(Eigen::Vector3d(0.5, -0.3, -0.4), target, perspective, 37.0 / 23.0), 37, 23, 5);
  }
}

TEST(ScreenTileBins, FarFromTheOriginAndWithTheEyeAmongKernelBoxes)
{
  // A million away: keys are relative to the nearest, not to the origin.
  FluidSurfaceRayCaster far;
  far.Build(Shifted(1e6));
  const Eigen::Vector3d shift(1e6, 1e6, 1e6);
  ExpectConservative(far,
    View(Eigen::Vector3d(-0.4, 0.35, 0.6) + shift, Eigen::Vector3d(0.11, 0.11, 0.11) + shift, true,
      1.0),
    24, 24, 8);
  // An eye among the kernels of the block's corner: those reaching behind
  // the eye plane go into every tile.
  FluidSurfaceRayCaster near;
  near.Build(raysuite::fluid::testing::FluidBlock(12));
  const std::size_t straddling = ExpectConservative(near,
    View(Eigen::Vector3d(0.01, 0.01, 0.01), Eigen::Vector3d(0.3, 0.3, 0.3), true, 1.0, 0.001), 24,
    24, 8);
  EXPECT_GT(straddling, 0u);
}

TEST(ScreenTileBins, ImagesEqualThoseOfTheCulledBvhTraversal)
{
  const SurfaceKernels kernels = raysuite::fluid::testing::FluidBlock(12);
  FluidSurfaceRayCaster binned, bvh;
  SurfaceSettings s;
  binned.Build(kernels, s);
  s.ScreenTileSize = 0;
  bvh.Build(kernels, s);
  const int w = 64, h = 48;
  for (const bool perspective : { true, false })
  {
    const auto view = View(
      Eigen::Vector3d(-0.4, 0.35, 0.6), Eigen::Vector3d(0.11, 0.11, 0.11), perspective, 4.0 / 3.0);
    const SurfaceImage a =
      SurfaceImageRenderer::Render(binned, view.data(), w, h, SurfaceShading());
    const SurfaceImage b = SurfaceImageRenderer::Render(bvh, view.data(), w, h, SurfaceShading());
    int differ = 0, hits = 0;
    for (int p = 0; p < w * h; ++p)
    {
      hits += b.RGBA[4 * p + 3] > 0;
      int most = 0;
      for (int c = 0; c < 4; ++c)
        most = std::max(most, std::abs(int(a.RGBA[4 * p + c]) - int(b.RGBA[4 * p + c])));
      EXPECT_LE(most, 1) << "pixel " << p;
      EXPECT_NEAR(a.Depth[p], b.Depth[p], 1e-6) << "pixel " << p;
      differ += most > 0;
    }
    EXPECT_GT(hits, w * h / 10);
    EXPECT_LE(differ, w * h / 500); // rounding ties only
    EXPECT_EQ(a.Counters.PrimaryRays, b.Counters.PrimaryRays);
    EXPECT_EQ(a.Counters.FirstPassHits, b.Counters.FirstPassHits);
    EXPECT_EQ(a.Counters.FullTraversals, b.Counters.FullTraversals);
    // One rank's rows of a distributed frame (rows 1, 4, 7, ...; tiles are
    // walked tile by tile): those rows as in the whole image, none other.
    const SurfaceImage rows = SurfaceImageRenderer::Render(
      binned, view.data(), w, h, SurfaceShading(), false, nullptr, 1, 3);
    for (int p = 0; p < w * h; ++p)
    {
      const bool mine = (p / w) % 3 == 1;
      for (int c = 0; c < 4; ++c)
        ASSERT_EQ(rows.RGBA[4 * p + c], mine ? a.RGBA[4 * p + c] : 0) << "pixel " << p;
      ASSERT_EQ(rows.Depth[p], mine ? a.Depth[p] : 1.0f) << "pixel " << p;
    }
    EXPECT_EQ(rows.Counters.PrimaryRays, std::uint64_t(w * (h / 3)));
  }
}

TEST(ScreenTileBins, FramesIntoKeptBuffersEqualFreshFrames)
{
  // The mapper keeps one image and one set of lists for every frame: what
  // the last frame left (another view, size, rows, or lists not built at
  // all) must change nothing.
  const SurfaceKernels kernels = raysuite::fluid::testing::FluidBlock(12);
  FluidSurfaceRayCaster caster;
  caster.Build(kernels, SurfaceSettings());
  SurfaceImage kept;
  ScreenTileBins bins;
  struct Frame
  {
    Eigen::Vector3d From;
    bool Perspective, Inside;
    int Width, Height, RowOffset, RowStride;
  };
  const Frame frames[] = { { { -0.4, 0.35, 0.6 }, true, false, 64, 48, 0, 1 },
    { { 0.5, -0.3, 0.45 }, false, false, 80, 45, 0, 1 },
    { { -0.4, 0.35, 0.6 }, true, true, 64, 48, 0, 1 },
    { { 0.3, 0.6, -0.5 }, true, false, 72, 60, 1, 3 },
    { { -0.4, 0.35, 0.6 }, true, false, 64, 48, 0, 1 } };
  for (const Frame& f : frames)
  {
    const auto view =
      View(f.From, Eigen::Vector3d(0.11, 0.11, 0.11), f.Perspective, double(f.Width) / f.Height);
    SurfaceImageRenderer::Render(caster, view.data(), f.Width, f.Height, SurfaceShading(), kept,
      bins, f.Inside, nullptr, f.RowOffset, f.RowStride);
    const SurfaceImage fresh = SurfaceImageRenderer::Render(caster, view.data(), f.Width, f.Height,
      SurfaceShading(), f.Inside, nullptr, f.RowOffset, f.RowStride);
    EXPECT_EQ(bins.IsValid(), !f.Inside) << "lists only for a camera outside the fluid";
    EXPECT_EQ(kept.Width, fresh.Width);
    EXPECT_EQ(kept.Height, fresh.Height);
    EXPECT_EQ(kept.RGBA, fresh.RGBA);
    EXPECT_EQ(kept.Depth, fresh.Depth);
    EXPECT_EQ(kept.Counters.PrimaryRays, fresh.Counters.PrimaryRays);
    EXPECT_EQ(kept.Counters.FirstPassHits, fresh.Counters.FirstPassHits);
    EXPECT_EQ(kept.Counters.KernelEvaluations, fresh.Counters.KernelEvaluations);
  }
}

TEST(ScreenTileBins, VectorWalksFindWhatOneKernelAtATimeFinds)
{
  // AVX2 tests four listed ellipsoids at a time; the same candidates to the
  // bit, so the same images and the same work.
  const SurfaceKernels kernels = raysuite::fluid::testing::FluidBlock(12);
  FluidSurfaceRayCaster caster;
  caster.Build(kernels, SurfaceSettings());
  const bool vector = FluidSurfaceRayCaster::GetVectorWalks();
  std::printf("vector walks %s on this CPU\n", vector ? "used" : "not available");
  for (const bool perspective : { true, false })
  {
    const auto view = View(
      Eigen::Vector3d(-0.4, 0.35, 0.6), Eigen::Vector3d(0.11, 0.11, 0.11), perspective, 4.0 / 3.0);
    FluidSurfaceRayCaster::SetVectorWalks(false);
    const SurfaceImage one =
      SurfaceImageRenderer::Render(caster, view.data(), 64, 48, SurfaceShading());
    FluidSurfaceRayCaster::SetVectorWalks(true);
    const SurfaceImage four =
      SurfaceImageRenderer::Render(caster, view.data(), 64, 48, SurfaceShading());
    FluidSurfaceRayCaster::SetVectorWalks(vector);
    EXPECT_EQ(one.RGBA, four.RGBA);
    EXPECT_EQ(one.Depth, four.Depth);
    EXPECT_GT(one.Counters.KernelCandidates, 1000u);
    EXPECT_EQ(one.Counters.KernelCandidates, four.Counters.KernelCandidates);
    EXPECT_EQ(one.Counters.KernelEvaluations, four.Counters.KernelEvaluations);
    EXPECT_EQ(one.Counters.Samples, four.Counters.Samples);
    EXPECT_EQ(one.Counters.BisectionSteps, four.Counters.BisectionSteps);
    EXPECT_EQ(one.Counters.FirstPassHits, four.Counters.FirstPassHits);
    EXPECT_EQ(one.Counters.FullTraversals, four.Counters.FullTraversals);
  }
}
