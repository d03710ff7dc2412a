// SPDX-License-Identifier: BSD-3-Clause
// Task-based volume rendering over MPI ranks (run by mpiexec -n 2 and -n 3):
// each rank holds one piece of the volume; the image assembled on rank 0
// must equal the single-block, single-rank reference, and the frame's work
// and traffic must show in the counters, totalled over the ranks.
#include "AutomaticBlockSize.h"
#include "TaskVolumeFixtures.h"
#include "TaskVolumePlainReference.h"
#include "TaskVolumeRenderer.h"

#include <gtest/gtest.h>

#include <mpi.h>

#include <algorithm>
#include <cstdio>

using namespace raysuite::tv;
using namespace raysuite::tv::fixtures;

namespace
{

int Rank()
{
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int Size()
{
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

/// This rank's piece: the extent cut k-d style (alternately along x, y, z)
/// into Size() pieces sharing their border vertices; with `withEmpty` the
/// last rank gets nothing.
FieldPiece MyPiece(const Field& f, bool withEmpty)
{
  const int ranks = withEmpty ? Size() - 1 : Size(), rank = Rank();
  if (rank >= ranks)
    return FieldPiece(f, { 0, 0, 0 }, { -1, -1, -1 });
  std::array<std::int64_t, 3> low{ 0, 0, 0 },
    high{ f.Volume.Dims[0] - 1, f.Volume.Dims[1] - 1, f.Volume.Dims[2] - 1 };
  int first = 0, count = ranks, axis = 0;
  while (count > 1)
  {
    const int half = count / 2;
    const std::int64_t cut = low[axis] + (high[axis] - low[axis]) * half / count;
    if (rank < first + half)
      high[axis] = cut, count = half;
    else
      low[axis] = cut, first += half, count -= half;
    axis = (axis + 1) % 3;
  }
  return FieldPiece(f, low, high);
}

} // namespace

TEST(TaskVolumeRanks, PiecesOverRanksMatchTheReference)
{
  const RankGroup ranks(MPI_COMM_WORLD);
  const Field f(37, 29, 23);
  const TransferFunction tf = Ramp(0.35f);
  RayCastOptions ray;
  ray.SampleDistance = 0.6;
  // One frame memory for all the frames, as the mapper keeps it: message
  // buffers and tile images of other tile sizes and views are reused.
  TaskVolumeRenderer::FrameMemory memory;
  for (bool withEmpty : { false, true })
  {
    if (withEmpty && Size() < 3)
      continue;
    const FieldPiece piece = MyPiece(f, withEmpty);
    for (bool parallel : { false, true })
      for (const auto& from : { std::array<double, 3>{ 40, -25, 18 },
             std::array<double, 3>{ -30, 35, -20 }, std::array<double, 3>{ 0.5, 0.3, 0.2 } })
      {
        if (parallel && from[0] < 1 && from[0] > 0)
          continue; // "inside" is a perspective case
        const raysuite::PixelCamera camera = Looking(f, from, parallel);
        for (const auto& [blockSize, tileSize] :
          { std::pair<std::int64_t, int>{ 5, 7 }, { 16, 1 }, { 100, 64 }, { 7, 13 }, { 2, 32 } })
        {
          const VolumeBlocks blocks(piece.Volume, blockSize);
          const TaskVolumeRenderer renderer(piece.Volume, blocks, tf, &ranks);
          TaskVolumeOptions options;
          options.Ray = ray;
          options.TileSize = tileSize;
          VolumeCounters counters;
          VolumeImage image;
          renderer.Render(camera, options, image, &counters, &memory);
          EXPECT_GT(counters.RenderTasks, 0u);
          EXPECT_GT(counters.BytesSent, 0u) << "tiles travel between ranks";
          if (Rank() != 0)
          {
            EXPECT_TRUE(image.Rgba.empty()) << "the picture is assembled on rank 0 only";
            continue;
          }
          const VolumeImage reference = TaskVolumeRenderer::Reference(f.Volume, tf, camera, ray);
          EXPECT_LE(MaxDifference(image, reference), 1.0 / 255)
            << "block " << blockSize << " tile " << tileSize
            << (parallel ? " parallel" : " perspective") << " from " << from[0]
            << (withEmpty ? " with an empty rank" : "");
          std::size_t sameDepth = 0;
          for (std::size_t p = 0; p < image.Depth.size(); ++p)
            sameDepth += image.Depth[p] == reference.Depth[p];
          EXPECT_EQ(sameDepth, image.Depth.size()) << "first significant sample";
        }
      }
  }
}

TEST(TaskVolumeRanks, PiecesOverRanksMatchThePlainReference)
{
  // The independent reference of TestTaskVolumeOracle.cpp (written from the
  // equations, nothing shared with the renderer) for the whole field, against
  // the picture the ranks assemble from their pieces: shaded and not, with
  // culling and early termination (allowed 1 - termination more), and a
  // negative control (one rank's piece mirrored) that fails the tolerance.
  const RankGroup ranks(MPI_COMM_WORLD);
  const Field f(37, 29, 23);
  const auto table = plain::RampTable(0.35f);
  const TransferFunction tf(table, 0.0, 1.2, 1.0);
  const plain::PlainTf plainTf{ table, 0.0, 1.2, 1.0 };
  const plain::PlainGrid grid = plain::ToPlain(f);
  const FieldPiece piece = MyPiece(f, false);
  FieldPiece mirrored = piece;
  if (Rank() == 1)
    std::reverse(mirrored.Values.begin(), mirrored.Values.end());
  mirrored.Volume.Values = mirrored.Values.empty() ? nullptr : mirrored.Values.data();
  double largest = 0;
  for (const bool parallel : { false, true })
    for (const bool shade : { false, true })
      for (const float termination : { 1.0f, 0.99f })
      {
        const raysuite::PixelCamera camera = Looking(f, { 40, -25, 18 }, parallel, 41, 29);
        TaskVolumeOptions options;
        options.TileSize = 8;
        options.Threads = 1;
        options.OpacityCulling = termination < 1;
        options.Ray.SampleDistance = 0.6;
        options.Ray.Shading = shade;
        options.Ray.EarlyTermination = termination;
        const VolumeBlocks blocks(piece.Volume, 5);
        const VolumeImage image =
          TaskVolumeRenderer(piece.Volume, blocks, tf, &ranks).Render(camera, options);
        const VolumeBlocks wrongBlocks(mirrored.Volume, 5);
        const VolumeImage wrong =
          TaskVolumeRenderer(mirrored.Volume, wrongBlocks, tf, &ranks).Render(camera, options);
        if (Rank() != 0)
          continue;
        plain::PlainShading shading;
        shading.On = shade;
        const plain::PlainImage reference =
          plain::PlainRayCast(grid, plainTf, plain::ToPlain(camera), 0.6, shading);
        const double error = plain::MaxError(image, reference);
        if (termination == 1.0f)
          largest = std::max(largest, error);
        EXPECT_LE(error, plain::Tolerance + (1.0 - termination))
          << (parallel ? "parallel" : "perspective") << (shade ? " shaded" : "") << " termination "
          << termination;
        EXPECT_GT(plain::MaxError(wrong, reference), 100 * plain::Tolerance + (1.0 - termination))
          << "rank 1's piece mirrored passes";
      }
  if (Rank() == 0)
    std::printf("%d ranks against the plain reference: largest error %.3g (tolerance %.3g)\n",
      Size(), largest, plain::Tolerance);
}

TEST(TaskVolumeRanks, AnOpaqueFrontRankCancelsTheRanksBehind)
{
  // Rank 0 holds a thin slab in front, the others the deep rest behind it;
  // opaque everywhere, rank 0's slab saturates every tile and tells the
  // others, whose pending tasks are then cancelled.
  const RankGroup ranks(MPI_COMM_WORLD);
  const Field f(40, 12, 10);
  std::array<std::int64_t, 3> low{ 0, 0, 0 }, high{ 2, 11, 9 };
  if (Rank() > 0)
  {
    const std::int64_t width = (39 - 2) / (Size() - 1);
    low[0] = 2 + width * (Rank() - 1);
    high[0] = Rank() == Size() - 1 ? 39 : low[0] + width;
  }
  const FieldPiece piece(f, low, high);
  std::vector<std::array<float, 4>> opaque(2, { 1.f, 0.5f, 0.2f, 1.f });
  const TransferFunction tf(opaque, -10, 10, 0.05);
  // Blocks of 12 cells: one across y and z, so a tile's front is one block.
  const VolumeBlocks blocks(piece.Volume, 12);
  const TaskVolumeRenderer renderer(piece.Volume, blocks, tf, &ranks);
  raysuite::PixelCamera camera = Looking(f, { -60, 0, 0 }, true, 96, 96);
  camera.ParallelScale = 3.5; // the volume fills the picture: every tile saturates
  TaskVolumeOptions options;
  options.TileSize = 8;
  // No early ray termination: per tile rank 0 takes about 28 samples per
  // ray, the others about 500, so rank 0 is done long before them.
  options.Ray.SampleDistance = 0.05;
  VolumeCounters counters;
  const VolumeImage image = renderer.Render(camera, options, &counters);
  // How many are cancelled depends on when rank 0's saturation reaches the
  // others: on a loaded machine (or with more ranks than cores) the ranks
  // behind may run first, and "more than half" failed 1 run in 4 under load.
  // Some must be: without cancelling none is.
  EXPECT_GT(counters.RenderTasksCancelled, 0u)
    << "tasks behind the opaque front are never run (" << counters.RenderTasksCancelled
    << " cancelled, " << counters.RenderTasks << " run)";
  if (Rank() == 0)
  {
    EXPECT_LE(
      MaxDifference(image, TaskVolumeRenderer::Reference(f.Volume, tf, camera, options.Ray)),
      1.0 / 255);
  }
}

TEST(TaskVolumeRanks, IdleCoreHelpersChangeNoPixel)
{
  // Rank 0 holds almost all of the volume, so the other ranks are done
  // early and their cores idle: rank 0's helper may render there. Who
  // renders a task must not matter: without culling (whose stop opacities
  // depend on the order tasks finish) the picture is the same bit for bit,
  // with it within 1/255 of the reference.
  const RankGroup ranks(MPI_COMM_WORLD);
  const Field f(41, 27, 19);
  std::array<std::int64_t, 3> low{ 0, 0, 0 }, high{ 34, 26, 18 };
  if (Rank() > 0)
  {
    low[0] = 34 + (Rank() - 1) * 6 / (Size() - 1);
    high[0] = Rank() == Size() - 1 ? 40 : 34 + Rank() * 6 / (Size() - 1);
  }
  const FieldPiece piece(f, low, high);
  const TransferFunction tf = Ramp(0.35f);
  const VolumeBlocks blocks(piece.Volume, 6);
  const TaskVolumeRenderer renderer(piece.Volume, blocks, tf, &ranks);
  TaskVolumeRenderer::FrameMemory memory;
  for (const auto& from :
    { std::array<double, 3>{ 45, -30, 20 }, std::array<double, 3>{ -35, 30, -25 } })
  {
    const raysuite::PixelCamera camera = Looking(f, from, false, 160, 120);
    for (bool culling : { false, true })
    {
      TaskVolumeOptions options;
      options.Ray.SampleDistance = 0.05; // frames long enough (0.1 s) for a helper to come in
      options.TileSize = 8;
      options.OpacityCulling = culling;
      VolumeImage with, without;
      VolumeCounters helped, alone;
      renderer.Render(camera, options, with, &helped, &memory);
      options.IdleCoreHelper = false;
      renderer.Render(camera, options, without, &alone, &memory);
      EXPECT_EQ(alone.HelperTasks, 0u);
      EXPECT_EQ(helped.RenderTasks + helped.RenderTasksCancelled,
        alone.RenderTasks + alone.RenderTasksCancelled)
        << "every task once, whoever runs it";
      if (Rank() != 0)
        continue;
      if (!culling)
      {
        EXPECT_EQ(with.Rgba, without.Rgba) << "from " << from[0];
        EXPECT_EQ(with.Depth, without.Depth) << "from " << from[0];
        EXPECT_EQ(helped.Samples, alone.Samples);
      }
      const VolumeImage reference =
        TaskVolumeRenderer::Reference(f.Volume, tf, camera, options.Ray);
      EXPECT_LE(MaxDifference(with, reference), 1.0 / 255)
        << "from " << from[0] << (culling ? " culling" : "");
    }
  }
}

TEST(TaskVolumeRanks, AutomaticBlockSizeIsOneAnswerOnEveryRank)
{
  // The ranks' pieces differ (rank 0's may be all empty where another's is
  // dense), but every rank must cut the volume alike: the blocks lie on one
  // global grid. Dense under a transparent-nowhere function, sparse under a
  // high threshold, so both answers come up.
  const RankGroup ranks(MPI_COMM_WORLD);
  const Field f(45, 38, 29);
  const FieldPiece piece = MyPiece(f, false);
  const VolumeBlocks b4(piece.Volume, 4), b8(piece.Volume, 8), b16(piece.Volume, 16);
  std::vector<std::int64_t> answers;
  for (float threshold : { 0.f, 0.45f, 0.8f, 0.95f })
  {
    std::vector<std::array<float, 4>> table(256);
    for (int i = 0; i < 256; ++i)
      table[std::size_t(i)] = { 1, 1, 1, float(i) / 255.f * 1.2f < threshold ? 0.f : 0.3f };
    const TransferFunction tf(table, 0.0, 1.2);
    const std::int64_t mine = std::int64_t(AutomaticBlockSize({ &b4, &b8, &b16 }, tf, &ranks));
    std::int64_t low = mine, high = mine;
    MPI_Allreduce(MPI_IN_PLACE, &low, 1, MPI_INT64_T, MPI_MIN, MPI_COMM_WORLD);
    MPI_Allreduce(MPI_IN_PLACE, &high, 1, MPI_INT64_T, MPI_MAX, MPI_COMM_WORLD);
    EXPECT_EQ(low, high) << "threshold " << threshold;
    answers.push_back(mine);
  }
  EXPECT_EQ(answers.front(), 2) << "dense: the largest blocks";
  EXPECT_EQ(answers.back(), 0) << "sparse: the smallest blocks";
}

int main(int argc, char** argv)
{
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  if (Rank() != 0)
    delete ::testing::UnitTest::GetInstance()->listeners().Release(
      ::testing::UnitTest::GetInstance()->listeners().default_result_printer());
  int failed = RUN_ALL_TESTS();
  MPI_Allreduce(MPI_IN_PLACE, &failed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return failed;
}
