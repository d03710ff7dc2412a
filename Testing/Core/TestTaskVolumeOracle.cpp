// SPDX-License-Identifier: BSD-3-Clause
// Task Volume against an independent reference (issue 22): a deliberately
// plain ray caster written here from the equations, sharing nothing with
// BlockRayCaster or TaskVolumeRenderer but the volume's values:
//   - one ray through the centre of each pixel (row 0 at the bottom,
//     PixelCamera's convention), perspective or parallel;
//   - samples at t = k * dt, k = 0, 1, ... (t: distance from the eye, or
//     from the image plane through it), those inside the volume's box;
//   - trilinear interpolation of the vertex values;
//   - nearest-entry transfer function lookup, opacity corrected to the step,
//     alpha = 1 - (1 - a)^(dt / unit), colour premultiplied;
//   - optionally two-sided headlight Phong shading from the gradient of the
//     trilinear interpolant;
//   - front-to-back compositing C += (1 - A) c, A += (1 - A) alpha, no
//     early termination, in double precision.
// The renderer (several blocks, tiles and threads, empty-block skipping,
// opacity culling, early termination, AVX2 packets) must match it within a
// tolerance set from the measured error, and pictures that are plausibly
// wrong (a mirrored volume, a 10% darker transfer function, one block left
// out, samples half a step off) must fail that same tolerance.
#include "TaskVolumePlainReference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

using namespace raysuite::tv;
using namespace raysuite::tv::fixtures;
using namespace raysuite::tv::plain;

namespace
{

/// The field of the fixtures through the ramp, for both renderers.
struct RampScene
{
  Field F{ 37, 29, 23 };
  PlainGrid Grid = ToPlain(F);
  std::vector<std::array<float, 4>> Table = RampTable(0.35f);
  TransferFunction Tf{ Table, 0.0, 1.2, 1.0 };
  PlainTf Plain{ Table, 0.0, 1.2, 1.0 };
  MacroCells Macro{ F.Volume, 4 };
};

struct Scene
{
  const char* Name;
  std::array<double, 3> From;
  bool Parallel;
  double Step;
};

} // namespace

TEST(TaskVolumeOracle, ThePlainReferenceHasTheClosedFormOfAConstantSlab)
{
  // A constant field: along every ray n samples of the same opacity a, so
  // A = 1 - (1 - a)^(n dt); colour = c A. The parallel camera looks along
  // -x through the slab; n is counted from t = k dt in the box.
  PlainGrid g{ { 11, 6, 5 }, { 0, 0, 0 }, { 1, 1, 1 }, std::vector<float>(11 * 6 * 5, 0.5f) };
  PlainTf tf{ { { 0.2f, 0.4f, 0.8f, 0.3f }, { 0.2f, 0.4f, 0.8f, 0.3f } }, 0.0, 1.0, 1.0 };
  for (double angle : { 0.0, 20.0, 40.0 })
  {
    const double r = angle * M_PI / 180;
    PlainCamera cam{ { 5 + 30 * std::cos(r), 2.5, 2 + 30 * std::sin(r) }, { 5, 2.5, 2 },
      { 0, 1, 0 }, 30, true, 1.5, 7, 5 };
    const double dt = 0.37;
    const PlainImage image = PlainRayCast(g, tf, cam, dt);
    int checked = 0;
    for (int y = 0; y < cam.H; ++y)
      for (int x = 0; x < cam.W; ++x)
      {
        // This pixel's ray, for the sample count.
        double forward[3] = { -std::cos(r), 0, -std::sin(r) }, right[3], up[3];
        Cross(forward, cam.Up, right);
        Normalize(right);
        Cross(right, forward, up);
        const double sx = (2.0 * (x + 0.5) / cam.W - 1) * 1.5 * 7.0 / 5.0,
                     sy = (2.0 * (y + 0.5) / cam.H - 1) * 1.5;
        double o[3], t0 = 0, t1 = INFINITY;
        for (int a = 0; a < 3; ++a)
          o[a] = cam.Eye[a] + sx * right[a] + sy * up[a];
        const double hi[3] = { 10, 5, 4 };
        for (int a = 0; a < 3; ++a)
          if (forward[a] != 0)
          {
            double ta = (0 - o[a]) / forward[a], tb = (hi[a] - o[a]) / forward[a];
            if (ta > tb)
              std::swap(ta, tb);
            t0 = std::max(t0, ta), t1 = std::min(t1, tb);
          }
          else if (o[a] < 0 || o[a] > hi[a])
            t1 = -1;
        long n = 0;
        for (long k = 0; double(k) * dt < t1; ++k)
          n += double(k) * dt >= t0;
        const double A = n ? 1 - std::pow(1 - double(0.3f), double(n) * dt) : 0.0;
        const double* p = &image.Rgba[std::size_t(4 * (y * cam.W + x))];
        EXPECT_NEAR(p[3], A, 1e-12) << "angle " << angle << " pixel " << x << "," << y;
        EXPECT_NEAR(p[2], double(0.8f) * A, 1e-12);
        checked += n > 0;
      }
    EXPECT_GT(checked, 20) << "most rays cross the slab";
  }
}

TEST(TaskVolumeOracle, ThePlainReferenceInterpolatesALinearRampExactly)
{
  // v = x / 10 along x through a 51-entry grey ramp of constant opacity
  // over [0, 1]. A parallel camera looks down -y (right = forward x up =
  // -x), so the ray of column c runs at world x = 9.75 - c / 2, where every
  // sample has the value x / 10, the entry round(50 v) and the colour
  // entry / 50; the box spans t in [22, 30]: 16 samples at dt = 0.5.
  PlainGrid g{ { 11, 9, 3 }, { 0, 0, 0 }, { 1, 1, 1 }, {} };
  for (long k = 0; k < 3; ++k)
    for (long j = 0; j < 9; ++j)
      for (long i = 0; i < 11; ++i)
        g.Values.push_back(float(double(i) / 10));
  PlainTf tf{ {}, 0.0, 1.0, 1.0 };
  for (int e = 0; e <= 50; ++e)
    tf.Rgba.push_back({ float(e) / 50.f, float(e) / 50.f, float(e) / 50.f, 0.1f });
  const PlainCamera cam{ { 5, 30, 1 }, { 5, 0, 1 }, { 0, 0, 1 }, 30, true, 0.5, 20, 2 };
  const PlainImage image = PlainRayCast(g, tf, cam, 0.5);
  const double A = 1 - std::pow(1 - double(0.1f), 16 * 0.5);
  for (int y = 0; y < cam.H; ++y)
    for (int c = 0; c < cam.W; ++c)
    {
      const double worldX = 9.75 - 0.5 * c;
      const int entry = int(std::floor(worldX / 10 * 50 + 0.5));
      const double* p = &image.Rgba[std::size_t(4 * (y * cam.W + c))];
      EXPECT_NEAR(p[3], A, 1e-12) << c;
      EXPECT_NEAR(p[0], entry / 50.0 * A, 1e-6) << c;
    }
}

TEST(TaskVolumeOracle, TaskVolumeMatchesThePlainReference)
{
  const RampScene scene;
  const Scene scenes[] = {
    { "perspective outside", { 40, -25, 18 }, false, 0.6 },
    { "parallel outside", { 40, -25, 18 }, true, 0.6 },
    { "perspective inside", { 0.5, 0.3, 0.2 }, false, 0.6 },
    { "perspective fine step", { -30, 35, -12 }, false, 0.25 },
    // Rays along -y: 50.123 keeps every sample at least 1e-3 voxel off a
    // cell face, where the trilinear gradient jumps and either side's value
    // is right (a renderer takes its block's cell, the reference floor()).
    { "parallel along an axis", { 0, 50.123, 0 }, true, 0.9 },
  };
  double largest[2] = { 0, 0 }, largestStopped[2] = { 0, 0 }; // termination 0.99, 0.9
  std::uint64_t leapSamples = 0, fullSamples = 0;
  for (const Scene& s : scenes)
    for (bool shade : { false, true })
    {
      const raysuite::PixelCamera camera = Looking(scene.F, s.From, s.Parallel, 41, 29);
      PlainShading shading;
      shading.On = shade;
      const PlainImage reference =
        PlainRayCast(scene.Grid, scene.Plain, ToPlain(camera), s.Step, shading);
      ASSERT_GT(TotalAlpha(reference), 5.0) << s.Name << ": the reference shows something";
      for (const auto& [blockSize, tileSize] :
        { std::pair<std::int64_t, int>{ 5, 7 }, { 8, 16 }, { 16, 64 }, { 3, 5 }, { 64, 8 } })
        for (bool packets : { true, false })
          for (float termination : { 1.0f, 0.99f, 0.9f })
            for (bool leap : { false, true })
            {
              if (shade && packets)
                continue; // shaded rays are never packets
              const VolumeBlocks blocks(scene.F.Volume, blockSize);
              TaskVolumeOptions options;
              options.TileSize = tileSize;
              options.Threads = 2;
              options.SkipEmptyBlocks = true;
              options.OpacityCulling = termination < 1;
              options.Ray.SampleDistance = s.Step;
              options.Ray.EarlyTermination = termination;
              options.Ray.Packets = packets;
              options.Ray.Shading = shade;
              // Space leaping over transparent macro cells of 4^3 cells.
              options.Ray.Leap = leap ? &scene.Macro : nullptr;
              VolumeCounters counters;
              const VolumeImage image = TaskVolumeRenderer(scene.F.Volume, blocks, scene.Tf)
                                          .Render(camera, options, &counters);
              const double error = MaxError(image, reference);
              const double allowed = Tolerance + (1.0 - termination);
              double& worst =
                termination == 1.0f ? largest[shade] : largestStopped[termination < 0.95f];
              worst = std::max(worst, error);
              EXPECT_LE(error, allowed)
                << s.Name << (shade ? " shaded" : "") << " block " << blockSize << " tile "
                << tileSize << (packets ? " packets" : "") << " termination " << termination
                << (leap ? " space leaping" : "");
              (leap ? leapSamples : fullSamples) += counters.Samples;
              EXPECT_GT(counters.RenderTasks, 1u) << "several blocks and tiles";
            }
    }
  std::printf(
    "largest error against the plain reference without termination: %.3g unshaded, %.3g shaded "
    "(tolerance %.3g); with termination 0.99: %.3g (allowed %.3g), 0.9: %.3g (allowed %.3g)\n",
    largest[0], largest[1], Tolerance, largestStopped[0], Tolerance + 0.01, largestStopped[1],
    Tolerance + 0.1);
  // Space leaping took fewer samples for the same pictures.
  EXPECT_LT(double(leapSamples), 0.95 * double(fullSamples));
  std::printf(
    "space leaping took %.3g of the samples\n", double(leapSamples) / double(fullSamples));
}

TEST(TaskVolumeOracle, WrongPicturesFailTheTolerance)
{
  const RampScene scene;
  const raysuite::PixelCamera camera = Looking(scene.F, { 40, -25, 18 }, false, 41, 29);
  const double step = 0.6;
  const PlainImage reference = PlainRayCast(scene.Grid, scene.Plain, ToPlain(camera), step);
  TaskVolumeOptions options;
  options.TileSize = 8;
  options.OpacityCulling = false;
  options.Ray.SampleDistance = step;
  const VolumeBlocks blocks(scene.F.Volume, 8);
  const double right = MaxError(
    TaskVolumeRenderer(scene.F.Volume, blocks, scene.Tf).Render(camera, options), reference);
  EXPECT_LE(right, Tolerance) << "the control itself";

  double smallest = INFINITY;
  // The consistency tests of TestTaskVolume.cpp and TestTaskVolumeRanks.cpp
  // (renderer against TaskVolumeRenderer::Reference or against itself in
  // another configuration) bound the largest difference by 1/255, or by
  // 0.011 where culling leaves out under 1% opacity: these wrong pictures
  // must fail those bounds too, so they are the controls of those tests.
  const double consistencyBound = 0.011;
  auto wrong = [&](const char* what, double error)
  {
    EXPECT_GT(error, 10 * Tolerance) << what << " passes the tolerance";
    EXPECT_GT(error, consistencyBound) << what << " passes the consistency tests' bound";
    smallest = std::min(smallest, error);
    std::printf("%-36s max error %.4f\n", what, error);
  };
  {
    // The volume mirrored along x.
    Field mirrored(37, 29, 23);
    const auto& d = scene.F.Volume.Dims;
    for (std::int64_t k = 0; k < d[2]; ++k)
      for (std::int64_t j = 0; j < d[1]; ++j)
        for (std::int64_t i = 0; i < d[0]; ++i)
          mirrored.Values[std::size_t(i + d[0] * (j + d[1] * k))] =
            scene.F.Values[std::size_t(d[0] - 1 - i + d[0] * (j + d[1] * k))];
    const VolumeBlocks mb(mirrored.Volume, 8);
    wrong("mirrored volume",
      MaxError(
        TaskVolumeRenderer(mirrored.Volume, mb, scene.Tf).Render(camera, options), reference));
  }
  {
    // The transfer function's colours 10% darker.
    const TransferFunction darker(RampTable(0.35f, 0.9f), 0.0, 1.2, 1.0);
    wrong("transfer function 10% darker",
      MaxError(
        TaskVolumeRenderer(scene.F.Volume, blocks, darker).Render(camera, options), reference));
  }
  {
    // One block (the one holding the field's maximum) left out.
    VolumeBlocks missing(scene.F.Volume, 8);
    const auto it = std::max_element(missing.Blocks.begin(), missing.Blocks.end(),
      [](const VolumeBlocks::Block& a, const VolumeBlocks::Block& b) { return a.Max < b.Max; });
    missing.Blocks.erase(it);
    wrong("one block left out",
      MaxError(
        TaskVolumeRenderer(scene.F.Volume, missing, scene.Tf).Render(camera, options), reference));
  }
  {
    // The picture upside down (row order).
    VolumeImage flipped =
      TaskVolumeRenderer(scene.F.Volume, blocks, scene.Tf).Render(camera, options);
    const VolumeImage src = flipped;
    for (int y = 0; y < flipped.Height; ++y)
      std::copy_n(&src.Rgba[std::size_t(4 * (flipped.Height - 1 - y) * flipped.Width)],
        4 * flipped.Width, &flipped.Rgba[std::size_t(4 * y * flipped.Width)]);
    wrong("rows in the wrong order", MaxError(flipped, reference));
  }
  {
    // The sample lattice half a step off (samples at (k + 1/2) dt): the
    // reference of a camera half a step closer along its view direction is
    // not this picture... it is, for parallel rays only; here the plain
    // reference moved instead.
    raysuite::PixelCamera moved = camera;
    double forward[3];
    double n = 0;
    for (int a = 0; a < 3; ++a)
      forward[a] = camera.FocalPoint[a] - camera.Position[a], n += forward[a] * forward[a];
    for (int a = 0; a < 3; ++a)
      moved.Position[a] -= 0.5 * step * forward[a] / std::sqrt(n),
        moved.FocalPoint[a] -= 0.5 * step * forward[a] / std::sqrt(n);
    wrong("samples half a step off",
      MaxError(
        TaskVolumeRenderer(scene.F.Volume, blocks, scene.Tf).Render(moved, options), reference));
  }
  std::printf(
    "right picture: %.3g; smallest wrong one: %.4f; tolerance %.3g\n", right, smallest, Tolerance);
}
