// SPDX-License-Identifier: BSD-3-Clause
// Task-based volume rendering (blocks x tiles, tree compositing, culling)
// against the single-block, single-tile, single-thread reference, and
// against closed forms.
#include "AutomaticBlockSize.h"
#include "BoxVisibilityOrder.h"
#include "IdleCoreWorker.h"
#include "MacroCells.h"
#include "TaskVolumeFixtures.h"
#include "TaskVolumeRenderer.h"
#include "TileImagePool.h"
#include "TupleValues.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <thread>

#include <sched.h>
#include <unistd.h>

using namespace raysuite::tv;

using namespace raysuite::tv::fixtures;

TEST(TaskVolume, BlocksAndTilesMatchTheReference)
{
  const Field f(37, 29, 23);
  const TransferFunction tf = Ramp(0.35f);
  RayCastOptions ray;
  ray.SampleDistance = 0.6;
  for (bool parallel : { false, true })
    for (const auto& from :
      { std::array<double, 3>{ 40, -25, 18 }, std::array<double, 3>{ 0.5, 0.3, 0.2 } })
    {
      if (parallel && from[0] < 1)
        continue; // "inside" is a perspective case
      const raysuite::PixelCamera camera = Looking(f, from, parallel);
      const VolumeImage reference = TaskVolumeRenderer::Reference(f.Volume, tf, camera, ray);
      double alpha = 0;
      for (std::size_t p = 0; p < reference.Depth.size(); ++p)
        alpha += reference.Rgba[4 * p + 3];
      ASSERT_GT(alpha, 1.0) << "the reference shows something";
      // Block sizes 1 (every cell a block) to larger than the volume, tiles
      // of 1 pixel to larger than the image.
      for (const auto& [blockSize, tileSize] : { std::pair<std::int64_t, int>{ 1, 64 }, { 5, 7 },
             { 5, 64 }, { 16, 1 }, { 100, 64 }, { 7, 13 } })
      {
        const VolumeBlocks blocks(f.Volume, blockSize);
        const TaskVolumeRenderer renderer(f.Volume, blocks, tf);
        {
          TaskVolumeOptions options;
          options.Ray = ray;
          options.TileSize = tileSize;
          options.OpacityCulling = false;
          VolumeCounters counters;
          const VolumeImage image = renderer.Render(camera, options, &counters);
          EXPECT_LE(MaxDifference(image, reference), 1.0 / 255)
            << "block " << blockSize << " tile " << tileSize
            << (parallel ? " parallel" : " perspective") << (from[0] < 1 ? " inside" : "");
          for (std::size_t p = 0; p < image.Depth.size(); ++p)
            ASSERT_EQ(image.Depth[p], reference.Depth[p])
              << "first significant sample, pixel " << p;
          EXPECT_GT(counters.RenderTasks, 0u);
        }
      }
    }
}

// The sample distance's default, 0, is the volume's smallest spacing (the
// display's default): the same picture, bit for bit, as that distance
// given, and not that of the next spacing; negative is refused.
TEST(TaskVolume, ZeroSampleDistanceIsTheSmallestSpacing)
{
  const Field f(37, 29, 23, { 0.9, 0.7, 1.1 });
  const TransferFunction tf = Ramp(0.35f);
  const raysuite::PixelCamera camera = Looking(f, { 40, -25, 18 }, false);
  const VolumeBlocks blocks(f.Volume, 8);
  const TaskVolumeRenderer renderer(f.Volume, blocks, tf);
  auto render = [&](double distance)
  {
    TaskVolumeOptions options;
    options.Ray.SampleDistance = distance;
    options.Threads = 1;
    return renderer.Render(camera, options);
  };
  EXPECT_EQ(TaskVolumeOptions().Ray.SampleDistance, 0.0);
  const VolumeImage automatic = render(0.0);
  const VolumeImage smallest = render(0.7);
  EXPECT_EQ(automatic.Rgba, smallest.Rgba);
  EXPECT_GT(MaxDifference(automatic, render(0.9)), 1e-3)
    << "another distance gives another picture";
  const RayCastOptions ray; // the reference resolves 0 too
  RayCastOptions given;
  given.SampleDistance = 0.7;
  EXPECT_EQ(TaskVolumeRenderer::Reference(f.Volume, tf, camera, ray).Rgba,
    TaskVolumeRenderer::Reference(f.Volume, tf, camera, given).Rgba);
  EXPECT_THROW(render(-0.5), std::invalid_argument);
}

TEST(TaskVolume, TransparentBlocksAreNeverRendered)
{
  const Field f(33, 33, 33, { 1, 1, 1 }, { 0, 0, 0 });
  std::vector<std::array<float, 4>> clear(16, { 1, 1, 1, 0 });
  const TransferFunction none(clear, 0, 1);
  const VolumeBlocks blocks(f.Volume, 8);
  VolumeCounters counters;
  const VolumeImage image = TaskVolumeRenderer(f.Volume, blocks, none)
                              .Render(Looking(f, { 60, 10, 20 }, false), {}, &counters);
  EXPECT_EQ(counters.BlocksSkippedEmpty, blocks.Blocks.size());
  EXPECT_EQ(counters.RenderTasks, 0u);
  EXPECT_EQ(counters.Samples, 0u);
  for (float c : image.Rgba)
    ASSERT_EQ(c, 0.f);
  // Only values above 0.3 are visible: blocks below stay unrendered.
  const TransferFunction ramp = Ramp(0.3f);
  TaskVolumeOptions skip, all;
  all.SkipEmptyBlocks = false;
  VolumeCounters a, b;
  const VolumeImage x =
    TaskVolumeRenderer(f.Volume, blocks, ramp).Render(Looking(f, { 60, 10, 20 }, false), skip, &a);
  const VolumeImage y =
    TaskVolumeRenderer(f.Volume, blocks, ramp).Render(Looking(f, { 60, 10, 20 }, false), all, &b);
  EXPECT_GT(a.BlocksSkippedEmpty, 0u);
  EXPECT_LT(a.RenderTasks, b.RenderTasks);
  EXPECT_LE(MaxDifference(x, y), 1.0 / 255) << "skipping empty blocks changes nothing";
}

TEST(TaskVolume, MacroCellsHoldTheRangeOfTheirCellsAndOneVertexMore)
{
  // Against brute force: vertices [m M - 1, (m + 1) M + 1] of each axis
  // (clamped), NaN left out, a macro cell of NaN only empty; sizes that do
  // not divide the cells, a flat axis.
  for (const auto& dims :
    { std::array<std::int64_t, 3>{ 37, 29, 23 }, std::array<std::int64_t, 3>{ 1, 17, 9 } })
    for (const std::int64_t size : { 1, 3, 8, 64 })
    {
      Field f(dims[0], dims[1], dims[2]);
      for (std::size_t v = 0; v < f.Values.size(); v += 13)
        f.Values[v] = std::nanf("");
      if (dims[0] == 1)
        std::fill(f.Values.begin(), f.Values.begin() + 17 * 3, std::nanf("")); // z 0..2 all NaN
      const MacroCells m(f.Volume, size);
      std::size_t empty = 0;
      for (std::int64_t mk = 0; mk < m.Count[2]; ++mk)
        for (std::int64_t mj = 0; mj < m.Count[1]; ++mj)
          for (std::int64_t mi = 0; mi < m.Count[0]; ++mi)
          {
            float lo = INFINITY, hi = -INFINITY;
            const std::int64_t mm[3] = { mi, mj, mk };
            std::int64_t a0[3], a1[3];
            for (int a = 0; a < 3; ++a)
              a0[a] = std::max<std::int64_t>(0, mm[a] * size - 1),
              a1[a] = std::min(dims[a] - 1, (mm[a] + 1) * size + 1);
            for (std::int64_t k = a0[2]; k <= a1[2]; ++k)
              for (std::int64_t j = a0[1]; j <= a1[1]; ++j)
                for (std::int64_t i = a0[0]; i <= a1[0]; ++i)
                {
                  const float x = f.Values[std::size_t(i + dims[0] * (j + dims[1] * k))];
                  if (!std::isnan(x))
                    lo = std::min(lo, x), hi = std::max(hi, x);
                }
            ASSERT_EQ(m.Min[m.Index(mi, mj, mk)], lo)
              << size << " " << mi << " " << mj << " " << mk;
            ASSERT_EQ(m.Max[m.Index(mi, mj, mk)], hi)
              << size << " " << mi << " " << mj << " " << mk;
            empty += !(lo <= hi);
          }
      const std::int64_t cells[3] = { std::max<std::int64_t>(1, dims[0] - 1), dims[1] - 1,
        dims[2] - 1 };
      for (int a = 0; a < 3; ++a)
        EXPECT_EQ(m.Count[a], (cells[a] + size - 1) / size);
      if (dims[0] == 1 && size == 1)
      {
        EXPECT_GT(empty, 0u) << "NaN-only macro cells";
      }
      // Transparent: a range inside the ramp's zero part (and one entry
      // more) only; NaN-only cells are transparent.
      const TransferFunction ramp = Ramp(0.35f);
      const auto transparent = m.Transparent(ramp);
      for (std::size_t c = 0; c < transparent.size(); ++c)
      {
        bool clear = true;
        if (m.Min[c] <= m.Max[c])
          for (int e = std::max(0, ramp.Index(m.Min[c]) - 1);
               e <= std::min(255, ramp.Index(m.Max[c]) + 1); ++e)
            clear = clear && ramp.Opacity(e) == 0;
        ASSERT_EQ(transparent[c] != 0, clear) << c;
      }
    }
}

TEST(TaskVolume, SpaceLeapingGivesThePictureWithoutItWithFewerSamples)
{
  // Leaping over transparent macro cells inside blocks: the same picture,
  // depth bit for bit and colour up to compositing's rounding (without
  // culling, whose results depend on when the front part's opacity
  // arrives), in packets and one ray at a
  // time, shaded, with NaN voxels, blocks smaller and larger than the macro
  // cells, from outside, inside and with parallel rays; and fewer samples.
  // A field whose visible part is a shell around a transparent core in a
  // transparent box, as a scan's head in air, plus the fixtures' field.
  Field shell(41, 35, 29, { 1, 1, 1 }, { 0, 0, 0 });
  for (std::int64_t k = 0; k < 29; ++k)
    for (std::int64_t j = 0; j < 35; ++j)
      for (std::int64_t i = 0; i < 41; ++i)
      {
        const double r = std::sqrt(
          (i - 20) * (i - 20) / 400.0 + (j - 17) * (j - 17) / 289.0 + (k - 14) * (k - 14) / 196.0);
        shell.Values[std::size_t(i + 41 * (j + 35 * k))] =
          float(r < 0.85 ? 0.55 : (r < 1.0 ? 1.0 : 0.05));
      }
  Field nan(37, 29, 23);
  for (std::size_t v = 0; v < nan.Values.size(); v += 97)
    nan.Values[v] = std::nanf("");
  std::uint64_t leapt = 0, full = 0;
  int cases = 0, exact = 0;
  std::uint64_t tasksLeapt = 0, tasksFull = 0;
  double largest = 0;
  for (const Field* f : { &shell, &nan })
    for (const std::int64_t macroSize : { 2, 4, 8 })
    {
      const MacroCells macro(f->Volume, macroSize);
      for (const float opacity : { 0.35f, 1.0f })
      {
        // The shell's core (0.55) visible at 0.35 opacity, hidden below 0.6 otherwise.
        std::vector<std::array<float, 4>> t(256);
        for (int i = 0; i < 256; ++i)
        {
          const float s = float(i) / 255.f;
          const float from = opacity < 1 ? 0.3f : 0.6f;
          t[std::size_t(i)] = { s, 1 - s, 0.5f,
            s < from ? 0.f : opacity * (s - from) / (1 - from) };
        }
        const TransferFunction tf(t, 0.0, 1.2, 1.0);
        for (const auto& [from, parallel] :
          { std::pair<std::array<double, 3>, bool>{ { 30, -20, 15 }, false },
            { { 0.5, 0.3, 0.2 }, false }, { { -25, 30, 40 }, true }, { { 0, 50.123, 0 }, true } })
          for (const std::int64_t blockSize : { 3, 16, 64 })
            for (const bool packets : { true, false })
              for (const bool shade : { false, true })
              {
                if (shade && packets)
                  continue;
                const raysuite::PixelCamera camera = Looking(*f, from, parallel, 47, 31);
                const VolumeBlocks blocks(f->Volume, blockSize);
                TaskVolumeOptions options;
                options.TileSize = 16;
                options.Threads = 2;
                options.OpacityCulling = false;
                options.Ray.SampleDistance = 0.45;
                options.Ray.EarlyTermination = 0.95f;
                options.Ray.Packets = packets;
                options.Ray.Shading = shade;
                VolumeCounters without, with;
                const VolumeImage a =
                  TaskVolumeRenderer(f->Volume, blocks, tf).Render(camera, options, &without);
                options.Ray.Leap = &macro;
                const VolumeImage b =
                  TaskVolumeRenderer(f->Volume, blocks, tf).Render(camera, options, &with);
                ++cases;
                // Every block's image is the same bit for bit; tiles that no
                // longer list a block whose visible part misses them composite
                // their others in another grouping (float rounding).
                const double difference = MaxDifference(a, b);
                largest = std::max(largest, difference);
                ASSERT_LE(difference, 1e-6)
                  << cases << " block " << blockSize << " macro " << macroSize
                  << (packets ? " packets" : "") << (shade ? " shaded" : "");
                exact += a.Rgba == b.Rgba;
                ASSERT_EQ(a.Depth, b.Depth) << cases;
                // Blocks smaller than a macro cell's reach are skipped whole
                // already, or not at all; from inside, rays may end before
                // the transparent part.
                const bool inside = std::abs(from[0]) < 1;
                if (blockSize >= 2 * macroSize && !inside)
                {
                  EXPECT_LT(with.Samples, without.Samples) << cases << " block " << blockSize;
                }
                else
                {
                  EXPECT_LE(with.Samples, without.Samples) << cases << " block " << blockSize;
                }
                // Blocks' visible parts cover fewer tiles, or none.
                EXPECT_LE(with.RenderTasks, without.RenderTasks);
                tasksLeapt += with.RenderTasks, tasksFull += without.RenderTasks;
                EXPECT_GT(with.Samples, 0u);
                leapt += with.Samples, full += without.Samples;
                // With culling on, the pictures match within what culling at
                // 0.95 may leave out (which tasks it stops depends on timing).
                if (blockSize == 16 && !shade)
                {
                  options.OpacityCulling = true;
                  options.Ray.EarlyTermination = 0.95f;
                  const VolumeImage c =
                    TaskVolumeRenderer(f->Volume, blocks, tf).Render(camera, options);
                  EXPECT_LE(MaxDifference(a, c), 0.05 + 1.0 / 255) << cases;
                }
              }
      }
    }
  std::printf("space leaping: %d of %d pictures equal bit for bit, the others within %.3g; %.3g of "
              "the samples "
              "taken\n",
    exact, cases, largest, double(leapt) / double(full));
  EXPECT_GT(exact, cases / 2);
  EXPECT_LT(tasksLeapt, tasksFull);
  std::printf("render tasks %.3g of those without\n", double(tasksLeapt) / double(tasksFull));
  EXPECT_LT(double(leapt), 0.9 * double(full));

  // Controls: macro cells that claim a narrower range than their cells hold
  // (each a single value, its minimum) leave visible samples out: the
  // picture changes, so the comparison above can fail.
  MacroCells lying(shell.Volume, 4);
  lying.Max = lying.Min;
  std::vector<std::array<float, 4>> t(256);
  for (int i = 0; i < 256; ++i)
    t[std::size_t(i)] = { 1, 1, 1, i < 80 ? 0.f : 0.5f };
  const TransferFunction tf(t, 0.0, 1.2, 1.0);
  const VolumeBlocks blocks(shell.Volume, 16);
  TaskVolumeOptions options;
  options.OpacityCulling = false;
  const raysuite::PixelCamera camera = Looking(shell, { 30, -20, 15 }, false, 47, 31);
  const VolumeImage right = TaskVolumeRenderer(shell.Volume, blocks, tf).Render(camera, options);
  options.Ray.Leap = &lying;
  const VolumeImage wrong = TaskVolumeRenderer(shell.Volume, blocks, tf).Render(camera, options);
  EXPECT_GT(MaxDifference(right, wrong), 0.05) << "lying macro cells change the picture";
  // Macro cells of another volume are refused.
  const Field other(9, 9, 9);
  const MacroCells foreign(other.Volume, 4);
  options.Ray.Leap = &foreign;
  EXPECT_THROW(
    TaskVolumeRenderer(shell.Volume, blocks, tf).Render(camera, options), std::invalid_argument);
}

TEST(TaskVolume, AnOpaqueFrontBlockCancelsTheBlocksBehind)
{
  Field f(41, 17, 17, { 1, 1, 1 }, { 0, 0, 0 });
  std::fill(f.Values.begin(), f.Values.end(), 1.0f);
  std::vector<std::array<float, 4>> opaque(8, { 0.8f, 0.4f, 0.2f, 0.9f });
  const TransferFunction tf(opaque, 0, 2);
  const VolumeBlocks blocks(f.Volume, 8); // 5 blocks along x
  raysuite::PixelCamera camera = Looking(f, { 80, 0, 0 }, true, 16, 16);
  camera.ParallelScale = 6;
  TaskVolumeOptions options;
  options.TileSize = 16;
  // One thread takes the tasks in priority order, front block first; with
  // two, a busy machine can let the back blocks finish before the front one
  // turns the tile opaque, and there is nothing left to cancel.
  options.Threads = 1;
  VolumeCounters culled, full;
  const VolumeImage a = TaskVolumeRenderer(f.Volume, blocks, tf).Render(camera, options, &culled);
  options.OpacityCulling = false;
  const VolumeImage b = TaskVolumeRenderer(f.Volume, blocks, tf).Render(camera, options, &full);
  EXPECT_EQ(full.RenderTasksCancelled, 0u);
  EXPECT_GT(culled.RenderTasksCancelled, 0u) << "blocks behind the opaque front block";
  EXPECT_LT(culled.Samples, full.Samples);
  EXPECT_LE(MaxDifference(a, b), 0.011) << "what culling leaves out is under 1% opacity";
}

TEST(TaskVolume, StopOpacityMakesTheWholeRayReachTheTermination)
{
  FrontOpacity front;
  front.X0 = 10, front.Y0 = 20, front.Width = 2, front.Height = 1, front.End = 1;
  front.Alpha = { 0.5f, 0.995f };
  const float t = 0.99f;
  EXPECT_EQ(front.StopOpacity(9, 20, t), t) << "outside the front part: nothing in front";
  EXPECT_EQ(front.StopOpacity(10, 21, t), t);
  const float stop = front.StopOpacity(10, 20, t);
  EXPECT_NEAR(0.5f + (1 - 0.5f) * stop, t, 1e-6f)
    << "front over the stopped ray is the termination opacity";
  EXPECT_LE(front.StopOpacity(11, 20, t), 0.f) << "opaque in front: no sample at all";
  EXPECT_EQ(front.StopOpacity(10, 20, 1.f), 1.f) << "termination 1: rays never stop early";
  front.Alpha[1] = 1.f;
  EXPECT_LE(front.StopOpacity(11, 20, 1.f), 0.f)
    << "fully opaque in front hides everything even then";
}

TEST(TaskVolume, RaysStopBehindOpaquePixelsOfTheFrontPart)
{
  // Opaque where y < 8 in the front block (x >= 32, the camera looks down
  // -x), faint everywhere else: the tile never saturates, so no task is
  // cancelled, but behind the opaque half the rays stop.
  Field f(41, 17, 17, { 1, 1, 1 }, { 0, 0, 0 });
  for (std::int64_t k = 0; k < 17; ++k)
    for (std::int64_t j = 0; j < 17; ++j)
      for (std::int64_t i = 0; i < 41; ++i)
        f.Values[std::size_t(i + 41 * (j + 17 * k))] = i >= 32 && j < 8 ? 1.0f : 0.4f;
  const TransferFunction tf = Ramp(0.6f);
  const VolumeBlocks blocks(f.Volume, 8); // 5 blocks along x
  raysuite::PixelCamera camera = Looking(f, { 80, 0, 0 }, true, 16, 16);
  camera.ParallelScale = 9;
  for (const bool packets : { true, false })
  {
    TaskVolumeOptions options;
    options.TileSize = 16;
    options.Threads = 1; // priority order: the front block first (see above)
    options.Ray.EarlyTermination = 0.99f;
    options.Ray.Packets = packets;
    VolumeCounters culled, full;
    const VolumeImage a = TaskVolumeRenderer(f.Volume, blocks, tf).Render(camera, options, &culled);
    options.OpacityCulling = false;
    const VolumeImage b = TaskVolumeRenderer(f.Volume, blocks, tf).Render(camera, options, &full);
    const VolumeImage reference = TaskVolumeRenderer::Reference(f.Volume, tf, camera, options.Ray);
    EXPECT_EQ(culled.RenderTasksCancelled, 0u) << "no tile is opaque all over";
    EXPECT_EQ(culled.RenderTasks, full.RenderTasks);
    EXPECT_LT(double(culled.Samples), 0.8 * double(full.Samples))
      << "rays behind the opaque half stop";
    EXPECT_LE(MaxDifference(a, reference), 1.0 / 255)
      << "as the single front-to-back ray, which stops there too";
    EXPECT_LE(MaxDifference(b, reference), 0.011)
      << "without culling the blocks behind add under 1% opacity";
    for (std::size_t p = 0; p < a.Depth.size(); ++p)
      ASSERT_EQ(a.Depth[p], reference.Depth[p])
        << "first significant sample, pixel " << p << " packets " << packets;
  }
}

TEST(TaskVolume, AReusedPictureKeepsNothingOfTheLastFrame)
{
  // The mapper keeps one picture for every frame; only the pixels no tile
  // image covers are cleared, so a smaller view must not show the last one.
  const Field f(37, 29, 23);
  const TransferFunction tf = Ramp(0.35f);
  const VolumeBlocks blocks(f.Volume, 8);
  const TaskVolumeRenderer renderer(f.Volume, blocks, tf);
  TaskVolumeOptions options;
  options.TileSize = 8;
  VolumeImage reused;
  renderer.Render(Looking(f, { 0.5, 0.3, 0.2 }, false), options, reused); // inside: every pixel
  const raysuite::PixelCamera far = Looking(f, { 120, -80, 60 }, false);
  renderer.Render(far, options, reused);
  const VolumeImage fresh = renderer.Render(far, options);
  std::size_t empty = 0;
  for (std::size_t p = 0; p < fresh.Depth.size(); ++p)
    empty += fresh.Rgba[4 * p + 3] == 0.f;
  ASSERT_GT(empty, fresh.Depth.size() / 4) << "the far view leaves much of the picture empty";
  EXPECT_EQ(reused.Rgba, fresh.Rgba);
  EXPECT_EQ(reused.Depth, fresh.Depth);
}

TEST(TaskVolume, FramesWithKeptMemoryEqualFramesWithout)
{
  // The mapper keeps one frame memory: tile images and block lists of the
  // last frame (another tile size, view, block size) must change nothing.
  const Field f(37, 29, 23);
  const TransferFunction tf = Ramp(0.35f);
  TaskVolumeRenderer::FrameMemory memory;
  int frames = 0;
  for (const auto& [blockSize, tileSize] :
    { std::pair<std::int64_t, int>{ 8, 8 }, { 5, 23 }, { 16, 3 }, { 7, 64 } })
    for (const auto& from :
      { std::array<double, 3>{ 40, -25, 18 }, std::array<double, 3>{ 0.5, 0.3, 0.2 } })
      for (bool culling : { true, false })
      {
        const VolumeBlocks blocks(f.Volume, blockSize);
        const TaskVolumeRenderer renderer(f.Volume, blocks, tf);
        TaskVolumeOptions options;
        options.TileSize = tileSize;
        options.OpacityCulling = culling;
        const raysuite::PixelCamera camera = Looking(f, from, false);
        VolumeImage kept;
        renderer.Render(camera, options, kept, nullptr, &memory);
        const VolumeImage fresh = renderer.Render(camera, options);
        EXPECT_EQ(kept.Rgba, fresh.Rgba) << "block " << blockSize << " tile " << tileSize;
        EXPECT_EQ(kept.Depth, fresh.Depth) << "block " << blockSize << " tile " << tileSize;
        ++frames;
      }
  EXPECT_EQ(frames, 16);
}

TEST(TaskVolume, ConstantSlabHasTheClosedFormOpacity)
{
  Field f(21, 11, 11, { 0.5, 0.5, 0.5 }, { 0, 0, 0 });
  std::fill(f.Values.begin(), f.Values.end(), 0.5f);
  std::vector<std::array<float, 4>> flat(4, { 1, 1, 1, 0.2f });
  const TransferFunction tf(flat, 0, 1);
  raysuite::PixelCamera camera = Looking(f, { -30, 0, 0 }, true, 1, 1);
  camera.ParallelScale = 0.1;
  RayCastOptions ray;
  ray.SampleDistance = 0.3;
  const VolumeImage image = TaskVolumeRenderer::Reference(f.Volume, tf, camera, ray);
  // The ray crosses x in [0, 10]: samples at t = k * 0.3 within [30 - 5 - 0, 30 + 5).
  const double t0 = 30 - 5, t1 = 30 + 5;
  int n = 0;
  for (int k = int(std::ceil(t0 / 0.3)); k * 0.3 < t1; ++k)
    ++n;
  const double a = 1 - std::pow(1 - 0.2, 0.3);
  EXPECT_NEAR(image.Rgba[3], 1 - std::pow(1 - a, n), 1e-5);
}

TEST(TaskVolume, NanVoxelsAreTransparentAndCounted)
{
  Field f(17, 17, 17, { 1, 1, 1 }, { 0, 0, 0 });
  f.Values[8 + 17 * (8 + 17 * 8)] = std::nanf("");
  const TransferFunction tf = Ramp(0.5f);
  const VolumeBlocks blocks(f.Volume, 4);
  VolumeCounters counters;
  const VolumeImage image =
    TaskVolumeRenderer(f.Volume, blocks, tf).Render(Looking(f, { 30, 5, 3 }, false), {}, &counters);
  EXPECT_GT(counters.NanSamples, 0u);
  for (float c : image.Rgba)
    ASSERT_TRUE(std::isfinite(c));
}

TEST(TaskVolume, DegenerateShapesAndSizes)
{
  for (const auto& dims :
    { std::array<std::int64_t, 3>{ 1, 1, 30 }, std::array<std::int64_t, 3>{ 3, 29, 23 } })
  {
    const Field f(dims[0], dims[1], dims[2], { 1, 1, 1 }, { 0, 0, 0 });
    const TransferFunction tf = Ramp(0.5f);
    const raysuite::PixelCamera camera = Looking(f, { 25, -14, 9 }, false);
    const VolumeImage reference = TaskVolumeRenderer::Reference(f.Volume, tf, camera, {});
    for (std::int64_t block : { 1, 1000 })
    {
      const VolumeBlocks blocks(f.Volume, block);
      TaskVolumeOptions options;
      options.OpacityCulling = false;
      options.TileSize = 1000;
      const VolumeImage image = TaskVolumeRenderer(f.Volume, blocks, tf).Render(camera, options);
      EXPECT_LE(MaxDifference(image, reference), 1.0 / 255)
        << dims[0] << "x" << dims[1] << "x" << dims[2];
    }
  }
  const Field f(5, 5, 5);
  EXPECT_THROW(VolumeBlocks(f.Volume, 0), std::invalid_argument);
  const VolumeBlocks blocks(f.Volume, 2);
  TaskVolumeOptions bad;
  bad.TileSize = 0;
  EXPECT_THROW(
    TaskVolumeRenderer(f.Volume, blocks, Ramp(0.5f)).Render(Looking(f, { 9, 0, 0 }, false), bad),
    std::invalid_argument);
}

TEST(TaskVolume, GradientsOnlyWhenShading)
{
  const Field f(25, 21, 19);
  const TransferFunction tf = Ramp(0.4f);
  const VolumeBlocks blocks(f.Volume, 6);
  const raysuite::PixelCamera camera = Looking(f, { 30, -20, 12 }, false);
  TaskVolumeOptions options;
  options.OpacityCulling = false;
  VolumeCounters flat, shaded;
  const VolumeImage a = TaskVolumeRenderer(f.Volume, blocks, tf).Render(camera, options, &flat);
  EXPECT_EQ(flat.GradientEvaluations, 0u) << "no shading, no gradient";
  options.Ray.Shading = true;
  const VolumeImage b = TaskVolumeRenderer(f.Volume, blocks, tf).Render(camera, options, &shaded);
  EXPECT_GT(shaded.GradientEvaluations, 0u);
  EXPECT_LE(shaded.GradientEvaluations, shaded.Samples);
  EXPECT_GT(MaxDifference(a, b), 0.01) << "shading changes the picture";
  const VolumeImage reference = TaskVolumeRenderer::Reference(f.Volume, tf, camera, options.Ray);
  EXPECT_LE(MaxDifference(b, reference), 1.0 / 255) << "shaded blocks match the shaded reference";
  for (float c : b.Rgba)
    ASSERT_TRUE(std::isfinite(c));
}

TEST(TaskVolume, TaskTraceListsEveryRenderAndComposite)
{
  const Field f(30, 30, 30, { 1, 1, 1 }, { 0, 0, 0 });
  const TransferFunction tf = Ramp(0.4f);
  const VolumeBlocks blocks(f.Volume, 8);
  TaskVolumeOptions options;
  options.TileSize = 16;
  options.TraceFile = testing::TempDir() + "raysuite_task_trace.json";
  VolumeCounters counters;
  TaskVolumeRenderer(f.Volume, blocks, tf)
    .Render(Looking(f, { 40, -30, 20 }, false), options, &counters);
  std::ifstream in(options.TraceFile);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto count = [&](const std::string& what)
  {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
      ++n;
    return n;
  };
  EXPECT_EQ(text.rfind("{\"traceEvents\": [", 0), 0u);
  EXPECT_EQ(count("\"cat\": \"render\""), counters.RenderTasks);
  EXPECT_EQ(count("\"cat\": \"composite\""), counters.CompositeSteps);
  EXPECT_GT(counters.CompositeSteps, 0u);
}

TEST(TaskVolume, SimdBlendingEqualsTheScalarBlend)
{
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (std::size_t n : { std::size_t(1), std::size_t(2), std::size_t(7), std::size_t(1000) })
  {
    std::vector<float> front(4 * n), back(4 * n), depth(n), backDepth(n);
    for (std::size_t p = 0; p < n; ++p)
    {
      const float a = u(rng), b = u(rng);
      for (int c = 0; c < 3; ++c)
      {
        front[4 * p + c] = a * u(rng);
        back[4 * p + c] = b * u(rng);
      }
      front[4 * p + 3] = a, back[4 * p + 3] = b;
      depth[p] = p % 3 ? float(p) : INFINITY;
      backDepth[p] = float(p) + 0.5f;
    }
    std::vector<float> scalar = front, scalarDepth = depth;
    TileImage::OverPixelsScalar(
      scalar.data(), scalarDepth.data(), back.data(), backDepth.data(), 0, n);
    TileImage::OverPixels(front.data(), depth.data(), back.data(), backDepth.data(), n);
    for (std::size_t i = 0; i < 4 * n; ++i)
      ASSERT_NEAR(front[i], scalar[i], 1e-6f) << "n " << n << " value " << i;
    EXPECT_EQ(depth, scalarDepth);
  }
  std::printf("AVX2 blending %s on this CPU\n", TileImage::HasAvx2() ? "used" : "not available");
}

TEST(TaskVolume, RayPacketsMatchOneRayAtATime)
{
  // NaN voxels, an opaque transfer function (early termination inside a
  // packet), blocks cut by the image edge, a three-vertex-thick volume.
  for (const auto& dims :
    { std::array<std::int64_t, 3>{ 37, 29, 23 }, std::array<std::int64_t, 3>{ 3, 29, 23 } })
  {
    Field f(dims[0], dims[1], dims[2]);
    for (std::size_t v = 0; v < f.Values.size(); v += 97)
      f.Values[v] = std::nanf("");
    for (const float opacity : { 0.35f, 1.0f })
    {
      const TransferFunction tf = Ramp(opacity);
      const raysuite::PixelCamera camera = Looking(f, { 30, -20, 15 }, false, 53, 31);
      const VolumeBlocks blocks(f.Volume, 7);
      TaskVolumeOptions options;
      options.TileSize = 16;
      options.OpacityCulling = false;
      options.Ray.SampleDistance = 0.45;
      options.Ray.EarlyTermination = 0.95f;
      VolumeCounters packed, single;
      const VolumeImage a =
        TaskVolumeRenderer(f.Volume, blocks, tf).Render(camera, options, &packed);
      options.Ray.Packets = false;
      const VolumeImage b =
        TaskVolumeRenderer(f.Volume, blocks, tf).Render(camera, options, &single);
      EXPECT_LE(MaxDifference(a, b), 1.0 / 255) << dims[0] << " opacity " << opacity;
      // The same samples, up to a ray that turns opaque one sample apart
      // (float against double positions).
      EXPECT_NEAR(double(packed.Samples), double(single.Samples), 1e-3 * double(single.Samples));
      EXPECT_NEAR(
        double(packed.NanSamples), double(single.NanSamples), 1e-2 * double(single.NanSamples) + 1);
      EXPECT_GT(packed.NanSamples, 0u) << dims[0] << " opacity " << opacity;
      EXPECT_GT(packed.Samples, 1000u) << dims[0] << " opacity " << opacity;
      std::size_t differentDepth = 0;
      for (std::size_t p = 0; p < a.Depth.size(); ++p)
        differentDepth += a.Depth[p] != b.Depth[p];
      EXPECT_LE(differentDepth, a.Depth.size() / 500) << "first significant samples";
    }
  }
  std::printf("AVX2 ray packets %s on this CPU\n", TileImage::HasAvx2() ? "used" : "not available");
}

TEST(TaskVolume, BoxOrderMatchesTheOrderRaysMeetTheBoxes)
{
  // Random k-d partitions of a box; from random eyes (outside and inside)
  // every ray must meet the boxes in the computed order.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int trial = 0; trial < 20; ++trial)
  {
    std::vector<AxisBox> boxes{ { { 0, 0, 0 }, { 10, 6, 8 } } };
    while (boxes.size() < 7)
    {
      const std::size_t pick = std::size_t(rng() % boxes.size());
      const int axis = int(rng() % 3);
      AxisBox a = boxes[pick], b = a;
      const double cut = a.Low[axis] + (0.2 + 0.6 * unit(rng)) * (a.High[axis] - a.Low[axis]);
      a.High[axis] = cut, b.Low[axis] = cut;
      boxes[pick] = a;
      boxes.push_back(b);
    }
    for (int e = 0; e < 10; ++e)
    {
      const std::array<double, 3> eye{ -10 + 30 * unit(rng), -10 + 26 * unit(rng),
        -10 + 28 * unit(rng) };
      const std::vector<int> order = BoxVisibilityOrder(boxes, eye);
      ASSERT_EQ(order.size(), boxes.size());
      std::vector<int> position(boxes.size());
      for (std::size_t k = 0; k < order.size(); ++k)
        position[std::size_t(order[k])] = int(k);
      for (int r = 0; r < 200; ++r)
      {
        std::array<double, 3> target{ 10 * unit(rng), 6 * unit(rng), 8 * unit(rng) }, dir{};
        for (int a = 0; a < 3; ++a)
          dir[a] = target[a] - eye[a];
        std::vector<std::pair<double, int>> hits;
        for (std::size_t b = 0; b < boxes.size(); ++b)
        {
          double t0 = 0, t1 = INFINITY;
          for (int a = 0; a < 3; ++a)
          {
            double a0 = (boxes[b].Low[a] - eye[a]) / dir[a],
                   a1 = (boxes[b].High[a] - eye[a]) / dir[a];
            if (a0 > a1)
              std::swap(a0, a1);
            t0 = std::max(t0, a0), t1 = std::min(t1, a1);
          }
          if (t1 > t0 + 1e-9)
            hits.push_back({ t0, int(b) });
        }
        std::sort(hits.begin(), hits.end());
        for (std::size_t k = 1; k < hits.size(); ++k)
          ASSERT_LT(
            position[std::size_t(hits[k - 1].second)], position[std::size_t(hits[k].second)])
            << "trial " << trial << " eye " << e << " ray " << r;
      }
    }
  }
  // Overlapping boxes have no order.
  EXPECT_THROW(BoxVisibilityOrder(
                 { { { 0, 0, 0 }, { 2, 2, 2 } }, { { 1, 1, 1 }, { 3, 3, 3 } } }, { -5, 0, 0 }),
    std::runtime_error);
}

TEST(TaskVolume, BlocksOfAPieceFollowTheGlobalGrid)
{
  const Field f(37, 29, 23);
  const FieldPiece piece(f, { 5, 0, 0 }, { 36, 28, 22 });
  const VolumeBlocks blocks(piece.Volume, 4);
  EXPECT_EQ(blocks.Count[0], 8); // global cells 5..35: blocks 1..8
  const auto& first = blocks.Blocks.front();
  EXPECT_EQ(first.Index[0], 1);
  EXPECT_EQ(first.Cell0[0], 0);
  EXPECT_EQ(first.Cell1[0], 3); // global cells 5, 6, 7
  EXPECT_EQ(first.Low[0], f.Volume.Origin[0] + f.Volume.Spacing[0] * 5.0);
  const VolumeBlocks whole(f.Volume, 4);
  EXPECT_EQ(whole.Blocks[1].High[0], first.High[0]) << "the same face, bit for bit";
  // A rank without data has no blocks.
  const FieldPiece none(f, { 0, 0, 0 }, { -1, -1, -1 });
  EXPECT_TRUE(VolumeBlocks(none.Volume, 4).Blocks.empty());
}

namespace
{
std::string TemporaryPath(const std::string& name)
{
  return (std::filesystem::temp_directory_path() /
    ("raysuite_" + std::to_string(::getpid()) + "_" + name))
    .string();
}
}

TEST(TaskVolume, BrickFileKeepsValuesAndRanges)
{
  Field f(37, 29, 23);
  f.Values[100] = NAN;
  const std::string path = TemporaryPath("bricks.tvb");
  WriteBrickFile(path, f.Volume, 8, "density");
  const BrickFileReader file(path);
  const BrickFileInfo& info = file.Info();
  EXPECT_EQ(info.Dims, f.Volume.Dims);
  EXPECT_EQ(info.ArrayName, "density");
  EXPECT_EQ(info.Count, (std::array<std::int64_t, 3>{ 5, 4, 3 }));
  const VolumeBlocks blocks(f.Volume, 8);
  ASSERT_EQ(info.Bricks(), blocks.Blocks.size());
  std::uint64_t nans = 0;
  for (std::size_t b = 0; b < info.Bricks(); ++b)
  {
    EXPECT_EQ(info.Min[b], blocks.Blocks[b].Min) << "brick " << b;
    EXPECT_EQ(info.Max[b], blocks.Blocks[b].Max) << "brick " << b;
    nans += info.Nans[b];
  }
  EXPECT_GE(nans, 1u) << "the NaN vertex is counted (in every brick that holds it)";
  // A brick's values: its cells and the far vertex layer.
  std::vector<float> brick(info.BrickValues());
  file.ReadBrick(6, brick.data()); // brick (1, 1, 0)
  for (std::int64_t k = 0; k <= 8; ++k)
    for (std::int64_t j = 0; j <= 8; ++j)
      for (std::int64_t i = 0; i <= 8; ++i)
        ASSERT_EQ(brick[std::size_t(i + 9 * (j + 9 * k))],
          f.Values[std::size_t((8 + i) + 37 * ((8 + j) + 29 * k))]);
  std::filesystem::remove(path);
}

TEST(TaskVolume, TupleValuesTakeAComponentOrTheMagnitude)
{
  const std::vector<double> tuples = { 3, 4, 12, -1, 0, 0, 0, 0, 0 };
  std::vector<float> out(3);
  TupleValues choice;
  choice.Components = 3;
  choice.Component = 1;
  choice.Extract(tuples.data(), 3, out.data());
  EXPECT_EQ(out, (std::vector<float>{ 4, 0, 0 }));
  choice.Magnitude = true;
  choice.Extract(tuples.data(), 3, out.data());
  EXPECT_EQ(out, (std::vector<float>{ 13, 1, 0 }));
  // One component: itself, never its absolute value.
  const std::vector<short> scalars = { -5, 7 };
  TupleValues single;
  single.Magnitude = true;
  single.Extract(scalars.data(), 2, out.data());
  EXPECT_EQ(out[0], -5.f);
  EXPECT_EQ(out[1], 7.f);
}

TEST(TaskVolume, BrickFileKeepsInfinitiesOutOfTheRange)
{
  Field f(37, 29, 23);
  float lo = INFINITY, hi = -INFINITY;
  for (const float v : f.Values)
    lo = std::min(lo, v), hi = std::max(hi, v);
  // In the middle, where the rays of the camera below pass.
  f.Values[std::size_t(18 + 37 * (14 + 29 * 11))] = INFINITY;
  f.Values[std::size_t(10 + 37 * (14 + 29 * 11))] = -INFINITY;
  f.Values[std::size_t(25 + 37 * (14 + 29 * 11))] = NAN;
  const std::string path = TemporaryPath("infinite.tvb");
  WriteBrickFile(path, f.Volume, 8, "density");
  auto file = std::make_shared<const BrickFileReader>(path);
  const BrickFileInfo& info = file->Info();
  EXPECT_EQ(info.ValueMin, lo);
  EXPECT_EQ(info.ValueMax, hi) << "the finite range: no infinity in it";
  EXPECT_EQ(info.NonFinite, 3);
  EXPECT_FALSE(info.RangeFromBricks);
  // Rendered offline as in memory (infinities at the transfer function's
  // ends, NaN transparent), over the stored range.
  std::vector<std::array<float, 4>> table(256);
  for (int i = 0; i < 256; ++i)
    table[std::size_t(i)] = { float(i) / 255.f, 0.3f, 1.f - float(i) / 255.f,
      0.2f + 0.6f * float(i) / 255.f };
  const TransferFunction tf(table, info.ValueMin, info.ValueMax);
  const raysuite::PixelCamera camera = Looking(f, { 40, -25, 18 }, false, 48, 36);
  TaskVolumeOptions options;
  options.Ray.SampleDistance = 0.6;
  options.Ray.EarlyTermination = 1.0f; // no ray stops before the NaN and the infinities
  options.TileSize = 8;
  const VolumeBlocks blocks(f.Volume, 8);
  VolumeCounters inMemory, offline;
  const VolumeImage expected =
    TaskVolumeRenderer(f.Volume, blocks, tf).Render(camera, options, &inMemory);
  std::vector<std::size_t> all(info.Bricks());
  for (std::size_t b = 0; b < all.size(); ++b)
    all[b] = b;
  BrickCache cache(file, all);
  const VolumeImage image = TaskVolumeRenderer(cache, tf).Render(camera, options, &offline);
  EXPECT_LE(MaxDifference(image, expected), 1.0 / 255);
  EXPECT_EQ(offline.NanSamples, inMemory.NanSamples);
  EXPECT_GT(inMemory.NanSamples, 0u)
    << "the camera's rays meet the NaN and the infinities (inf - inf is NaN)";
  std::filesystem::remove(path);

  // No finite value at all: the range is [0, 0], not [inf, -inf].
  Field nan(5, 5, 5);
  std::fill(nan.Values.begin(), nan.Values.end(), NAN);
  nan.Values[7] = INFINITY;
  WriteBrickFile(path, nan.Volume, 4, "density");
  const BrickFileReader empty(path);
  EXPECT_EQ(empty.Info().ValueMin, 0.f);
  EXPECT_EQ(empty.Info().ValueMax, 0.f);
  EXPECT_EQ(empty.Info().NonFinite, 125);
  std::filesystem::remove(path);
}

TEST(TaskVolume, OfflineBricksRenderAsTheVolumeInMemory)
{
  const Field f(37, 29, 23);
  const std::string path = TemporaryPath("offline.tvb");
  WriteBrickFile(path, f.Volume, 8, "density", true);
  const TransferFunction tf = Ramp(0.35f);
  const raysuite::PixelCamera camera = Looking(f, { 40, -25, 18 }, false, 48, 36);
  TaskVolumeOptions options;
  options.Ray.SampleDistance = 0.6;
  options.TileSize = 8;
  options.Threads = 1; // deterministic order: reads go first, as near as their tasks
  const VolumeBlocks blocks(f.Volume, 8);
  VolumeCounters inMemory;
  const VolumeImage expected =
    TaskVolumeRenderer(f.Volume, blocks, tf).Render(camera, options, &inMemory);

  auto file = std::make_shared<const BrickFileReader>(path);
  std::vector<std::size_t> all(file->Info().Bricks());
  for (std::size_t b = 0; b < all.size(); ++b)
    all[b] = b;
  BrickCache cache(file, all);
  const TaskVolumeRenderer offline(cache, tf);
  options.TraceFile = TemporaryPath("offline_trace.json");
  VolumeCounters first;
  const VolumeImage image = offline.Render(camera, options, &first);
  EXPECT_LE(MaxDifference(image, expected), 1.0 / 255);
  EXPECT_EQ(first.Samples, inMemory.Samples);
  EXPECT_EQ(first.BlocksLoaded, inMemory.BlocksVisible) << "each visible non-empty brick read once";
  EXPECT_LT(first.BlocksLoaded, all.size()) << "the transparent ones are never read";
  EXPECT_EQ(first.BytesRead, first.BlocksLoaded * 9 * 9 * 9 * sizeof(float));
  // Rendering starts before the last brick is in (thesis Fig. 5.6).
  std::ifstream in(options.TraceFile);
  const std::string trace((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  double firstRender = INFINITY, lastRead = 0;
  for (std::size_t at = trace.find("{\"name\""); at != std::string::npos;
       at = trace.find("{\"name\"", at + 1))
  {
    const bool io = trace.compare(at, 12, "{\"name\": \"io") == 0,
               render = trace.compare(at, 16, "{\"name\": \"render") == 0;
    const double ts = std::stod(trace.substr(trace.find("\"ts\": ", at) + 6));
    const double dur = std::stod(trace.substr(trace.find("\"dur\": ", at) + 7));
    if (io)
      lastRead = std::max(lastRead, ts + dur);
    if (render)
      firstRender = std::min(firstRender, ts);
  }
  EXPECT_LT(firstRender, lastRead) << "I/O and rendering overlap";
  std::filesystem::remove(options.TraceFile);
  options.TraceFile.clear();
  // Kept: the next frame reads nothing.
  VolumeCounters second;
  const VolumeImage again = offline.Render(camera, options, &second);
  EXPECT_EQ(second.BlocksLoaded, 0u);
  EXPECT_LE(MaxDifference(again, expected), 1.0 / 255);
  std::filesystem::remove(path);
}

TEST(TaskVolume, OfflineTransparentOrHiddenBricksAreNeverRead)
{
  const Field f(40, 12, 10);
  const std::string path = TemporaryPath("hidden.tvb");
  WriteBrickFile(path, f.Volume, 4, "density");
  auto file = std::make_shared<const BrickFileReader>(path);
  std::vector<std::size_t> all(file->Info().Bricks());
  for (std::size_t b = 0; b < all.size(); ++b)
    all[b] = b;
  raysuite::PixelCamera camera = Looking(f, { -60, 0, 0 }, true, 24, 24);
  camera.ParallelScale = 3.5;
  TaskVolumeOptions options;
  options.TileSize = 8;
  options.Threads = 1;
  {
    // Transparent everywhere: no work, nothing read.
    BrickCache cache(file, all);
    std::vector<std::array<float, 4>> clear(2, { 1.f, 1.f, 1.f, 0.f });
    VolumeCounters c;
    TaskVolumeRenderer(cache, TransferFunction(clear, -10, 10)).Render(camera, options, &c);
    EXPECT_EQ(c.BlocksLoaded, 0u);
    EXPECT_EQ(c.RenderTasks, 0u);
  }
  {
    // Opaque everywhere: the bricks behind the front layer are never read.
    BrickCache cache(file, all);
    std::vector<std::array<float, 4>> opaque(2, { 1.f, 0.5f, 0.2f, 1.f });
    VolumeCounters c;
    TaskVolumeRenderer(cache, TransferFunction(opaque, -10, 10, 0.05)).Render(camera, options, &c);
    EXPECT_GT(c.BlocksLoaded, 0u);
    EXPECT_LT(c.BlocksLoaded, all.size() / 2) << "most of the 10 layers of bricks stay on disk";
  }
  std::filesystem::remove(path);
}

TEST(TaskVolume, BadBrickFilesAreRefused)
{
  EXPECT_THROW(BrickFileReader("/nonexistent/volume.tvb"), std::runtime_error);
  const std::string path = TemporaryPath("notbricks.tvb");
  std::ofstream(path) << "not HDF5";
  try
  {
    BrickFileReader bad(path);
    ADD_FAILURE() << "a text file was read as bricks";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  // Writing to a folder that does not exist leaves nothing behind.
  const Field f(5, 5, 5);
  EXPECT_THROW(WriteBrickFile("/nonexistent/x.tvb", f.Volume, 2, "v"), std::runtime_error);
  EXPECT_THROW(WriteBrickFile(path, f.Volume, 0, "v"), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(TaskVolume, AutomaticBlockSizeIsLargeForDenseAndSmallForSparseVolumes)
{
  // A 33^3 volume, 1 on the vertices [14, 18]^3 and 0 elsewhere: the cube
  // meets 2^3 blocks of 8 cells (4,096 cells), 2^3 blocks of 16 (32,768)
  // and the one block of 32 (32,768).
  ScalarVolume v;
  v.Dims = { 33, 33, 33 };
  std::vector<float> values(33 * 33 * 33, 0.f);
  auto cube = [&]
  {
    for (int k = 14; k <= 18; ++k)
      for (int j = 14; j <= 18; ++j)
        for (int i = 14; i <= 18; ++i)
          values[std::size_t(i + 33 * (j + 33 * k))] = 1.f;
  };
  cube();
  v.Values = values.data();
  const VolumeBlocks b8(v, 8), b16(v, 16), b32(v, 32);
  const std::vector<const VolumeBlocks*> cuts{ &b8, &b16, &b32 };
  const TransferFunction sparse({ { 1, 1, 1, 0 }, { 1, 1, 1, 0.5f } }, 0.0, 1.0);
  const TransferFunction dense({ { 1, 1, 1, 0.1f }, { 1, 1, 1, 0.5f } }, 0.0, 1.0);
  // Against the smallest cut, not the next: blocks of 32 add nothing to
  // those of 16, but 16 already hold 8 times the cells of 8.
  EXPECT_EQ(AutomaticBlockSize(cuts, sparse, nullptr), 0u)
    << "larger blocks would render 8x the cells";
  EXPECT_EQ(AutomaticBlockSize(cuts, dense, nullptr), 2u)
    << "nothing to skip: the largest, fewest tasks and set-ups";
  EXPECT_EQ(AutomaticBlockSize({ &b16, &b32 }, sparse, nullptr), 1u) << "no more cells: the larger";
  // NaN blocks are empty, like transparent ones.
  std::fill(values.begin(), values.end(), std::nanf(""));
  cube();
  const VolumeBlocks n8(v, 8), n16(v, 16);
  EXPECT_EQ(AutomaticBlockSize({ &n8, &n16 }, dense, nullptr), 0u);
}

#ifdef __linux__
TEST(IdleCoreWorker, RunsEveryJobOnOneThreadAtIdlePriorityOnEveryCore)
{
  ASSERT_TRUE(IdleCoreWorker::Available());
  IdleCoreWorker worker;
  std::thread::id first, second;
  int policy = -1, cores = 0;
  worker.Start(
    [&]
    {
      first = std::this_thread::get_id();
      policy = sched_getscheduler(0);
      cpu_set_t set;
      CPU_ZERO(&set);
      if (sched_getaffinity(0, sizeof set, &set) == 0)
        cores = CPU_COUNT(&set);
    });
  worker.Wait();
  worker.Start([&] { second = std::this_thread::get_id(); });
  worker.Wait();
  EXPECT_NE(first, std::this_thread::get_id()) << "a thread of its own";
  EXPECT_EQ(first, second) << "kept from job to job, not one thread per frame";
  EXPECT_EQ(policy, SCHED_IDLE) << "runs only on a core nothing else wants";
  EXPECT_EQ(cores, int(sysconf(_SC_NPROCESSORS_ONLN)))
    << "any core, not only the one this rank is bound to";
}

TEST(IdleCoreWorker, WaitThrowsWhatTheJobThrew)
{
  IdleCoreWorker worker;
  worker.Start([] { throw std::runtime_error("brick unreadable"); });
  EXPECT_THROW(worker.Wait(), std::runtime_error);
  bool ran = false;
  worker.Start([&] { ran = true; });
  EXPECT_NO_THROW(worker.Wait());
  EXPECT_TRUE(ran) << "the thread lives on";
}
#endif

// Over ranks, the idle-core helper renders into images that the rank's main
// thread composites and gives back: a frame's images pass from one thread
// to the other. The pool must hand them back round instead of making new
// ones every frame (page faults) while the other thread's list grows.
TEST(TileImagePool, ImagesGivenBackOnOneThreadAreTakenOnAnother)
{
  TileImagePool pool;
  const std::size_t perFrame = 100, pixels = 64 * 64;
  for (int frame = 0; frame < 10; ++frame)
  {
    // Taken on this thread, given back on another (alive at the same time,
    // so the two are different threads).
    std::vector<std::unique_ptr<TileImage>> images;
    for (std::size_t k = 0; k < perFrame; ++k)
      images.push_back(pool.Take(pixels));
    for (const auto& image : images)
    {
      ASSERT_TRUE(image);
      EXPECT_GE(image->Rgba.capacity(), 4 * pixels);
      EXPECT_GE(image->Depth.capacity(), pixels);
    }
    std::thread giver(
      [&]
      {
        for (auto& image : images)
          pool.Give(std::move(image));
      });
    giver.join();
  }
  // The first frame makes them all; the second makes those the giver kept
  // for itself; after that, none.
  EXPECT_LE(pool.Made(), perFrame + TileImagePool::LocalCapacity);
  EXPECT_EQ(pool.Size(), pool.Made()) << "every image made is held, none lost";
  pool.Give(nullptr);
  EXPECT_EQ(pool.Size(), pool.Made()) << "nothing is no image";
}

// A screenshot larger than the view renders tiles (VTK's window-to-image
// magnification): each tile a narrower angle and a shifted window centre.
// The tiles must assemble the whole picture; without the window centre
// every tile would be the middle of the picture (issue 24's GUI montage).
TEST(TaskVolume, TiledWindowsAssembleTheWholePicture)
{
  const Field f(37, 29, 23);
  const TransferFunction tf = Ramp(0.35f);
  const VolumeBlocks blocks(f.Volume, 8);
  const TaskVolumeRenderer renderer(f.Volume, blocks, tf);
  TaskVolumeOptions options;
  options.Ray.SampleDistance = 0.6;
  options.TileSize = 8;
  const int m = 2, w = 20, h = 15;
  for (bool parallel : { false, true })
  {
    const raysuite::PixelCamera whole = Looking(f, { 40, -25, 18 }, parallel, m * w, m * h);
    const VolumeImage full = renderer.Render(whole, options);
    double largest = 0, unshifted = 0;
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i)
      {
        raysuite::PixelCamera tile = whole;
        tile.Width = w, tile.Height = h;
        tile.ViewAngle = 2 * std::atan(std::tan(whole.ViewAngle * M_PI / 360) / m) * 180 / M_PI;
        tile.ParallelScale = whole.ParallelScale / m;
        const VolumeImage centred = renderer.Render(tile, options);
        tile.WindowCenter[0] = 2 * i - m + 1, tile.WindowCenter[1] = 2 * j - m + 1;
        const VolumeImage image = renderer.Render(tile, options);
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x)
            for (int c = 0; c < 4; ++c)
            {
              const float expected =
                full.Rgba[std::size_t(4 * ((j * h + y) * full.Width + i * w + x) + c)];
              const std::size_t at = std::size_t(4 * (y * w + x) + c);
              largest = std::max(largest, double(std::abs(image.Rgba[at] - expected)));
              unshifted = std::max(unshifted, double(std::abs(centred.Rgba[at] - expected)));
            }
      }
    EXPECT_LE(largest, 1e-5) << (parallel ? "parallel" : "perspective");
    EXPECT_GT(unshifted, 0.05) << "negative control: the tiles without their window centre";
  }
}
