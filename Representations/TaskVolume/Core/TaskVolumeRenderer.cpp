// SPDX-License-Identifier: BSD-3-Clause
#include "TaskVolumeRenderer.h"

#include <tbb/concurrent_priority_queue.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace raysuite::tv
{
namespace
{

/// One tile: its blocks front to back and the compositing tree over them.
struct TileWork
{
  int X0, Y0, W, H;
  std::vector<std::uint32_t> Blocks;          ///< visibility order, front first
  std::vector<std::unique_ptr<TileImage>> Images; ///< per position: the leaf, then the subtree it receives
  std::vector<std::uint8_t> Empty;            ///< per position: nothing to composite (cancelled)
  std::unique_ptr<std::atomic<int>[]> Arrivals; ///< per tree node (level, index)
  std::vector<std::size_t> LevelOffset;
  std::atomic<std::size_t> Cancelled{ SIZE_MAX }; ///< positions from here on are cancelled
};

/// One task of the trace.
struct TraceEvent
{
  const char* Kind;
  double Start, Duration; // microseconds since the frame began
  int Thread;
  std::uint32_t Block, Tile;
};

struct Task
{
  double Priority; // smaller: sooner
  std::uint32_t Order;
  std::uint32_t Tile, Position;
  bool operator<(const Task& o) const
  {
    // concurrent_priority_queue pops the largest: invert.
    return Priority != o.Priority ? Priority > o.Priority : Order > o.Order;
  }
};

} // namespace

TaskVolumeRenderer::TaskVolumeRenderer(const ScalarVolume& volume, const VolumeBlocks& blocks, const TransferFunction& tf)
  : Volume(volume)
  , Blocks(blocks)
  , Tf(tf)
{
}

VolumeImage TaskVolumeRenderer::Reference(const ScalarVolume& volume, const TransferFunction& tf,
  const VolumeCamera& camera, const RayCastOptions& options)
{
  const VolumeBlocks one(volume, std::max({ volume.Dims[0], volume.Dims[1], volume.Dims[2] }));
  const BlockRayCaster caster(volume, tf, options);
  const auto frame = camera.MakeFrame();
  TileImage tile;
  tile.Reset(0, 0, camera.Width, camera.Height);
  VolumeCounters ignored;
  caster.Render(camera, frame, one.Blocks.front(), tile, ignored);
  return { camera.Width, camera.Height, std::move(tile.Rgba), std::move(tile.Depth) };
}

VolumeImage TaskVolumeRenderer::Render(const VolumeCamera& camera, const TaskVolumeOptions& options,
  VolumeCounters* counters) const
{
  if (options.TileSize < 1)
    throw std::invalid_argument("tile size must be at least one pixel");
  const auto frame = camera.MakeFrame();
  const BlockRayCaster caster(Volume, Tf, options.Ray);
  const int ts = options.TileSize, tx = (camera.Width + ts - 1) / ts, ty = (camera.Height + ts - 1) / ts;
  std::vector<TileWork> tiles(std::size_t(tx) * std::size_t(ty));
  for (int j = 0; j < ty; ++j)
    for (int i = 0; i < tx; ++i)
    {
      TileWork& t = tiles[std::size_t(j) * std::size_t(tx) + std::size_t(i)];
      t.X0 = i * ts, t.Y0 = j * ts;
      t.W = std::min(ts, camera.Width - t.X0), t.H = std::min(ts, camera.Height - t.Y0);
    }

  // The camera in block coordinates (for parallel projection: far behind the image plane).
  double eye[3];
  for (int a = 0; a < 3; ++a)
    eye[a] = camera.Parallel ? camera.Position[a] - 1e6 * frame.Forward[a] * (Volume.Spacing[a] * double(Volume.Dims[a]) + 1)
                             : camera.Position[a];
  std::array<std::int64_t, 3> eyeBlock{};
  for (int a = 0; a < 3; ++a)
  {
    const double cellsPerBlock = double(Blocks.Blocks.front().Cell1[a] - Blocks.Blocks.front().Cell0[a]);
    const double g = std::floor((eye[a] - Volume.Origin[a]) / (Volume.Spacing[a] * cellsPerBlock));
    eyeBlock[a] = std::int64_t(std::clamp(g, -1e15, 1e15));
  }
  auto manhattan = [&](const VolumeBlocks::Block& b) {
    double m = 0;
    for (int a = 0; a < 3; ++a)
      m += std::abs(double(b.Index[a] - eyeBlock[a]));
    return m;
  };

  // Visible, non-empty blocks per tile from each block's screen rectangle.
  VolumeCounters total;
  for (std::uint32_t b = 0; b < Blocks.Blocks.size(); ++b)
  {
    const auto& block = Blocks.Blocks[b];
    if (options.SkipEmptyBlocks && (!(block.Min <= block.Max) || Tf.Transparent(block.Min, block.Max)))
    {
      ++total.BlocksSkippedEmpty;
      continue;
    }
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    bool everywhere = false;
    for (int c = 0; c < 8; ++c)
    {
      double p[3], rel[3];
      for (int a = 0; a < 3; ++a)
      {
        p[a] = (c >> a & 1) ? block.High[a] : block.Low[a];
        rel[a] = p[a] - camera.Position[a];
      }
      const double z = rel[0] * frame.Forward[0] + rel[1] * frame.Forward[1] + rel[2] * frame.Forward[2];
      const double u = rel[0] * frame.Right[0] + rel[1] * frame.Right[1] + rel[2] * frame.Right[2];
      const double v = rel[0] * frame.Up[0] + rel[1] * frame.Up[1] + rel[2] * frame.Up[2];
      if (!camera.Parallel && z <= 1e-9)
      {
        everywhere = true; // the block reaches behind the eye
        break;
      }
      const double px = ((camera.Parallel ? u : u / z) / (frame.HalfHeight * frame.Aspect) + 1) * 0.5 * camera.Width;
      const double py = ((camera.Parallel ? v : v / z) / frame.HalfHeight + 1) * 0.5 * camera.Height;
      x0 = std::min(x0, px), x1 = std::max(x1, px), y0 = std::min(y0, py), y1 = std::max(y1, py);
    }
    int i0 = 0, i1 = tx - 1, j0 = 0, j1 = ty - 1;
    if (!everywhere)
    {
      // One pixel of margin: a pixel centre on the rectangle's edge.
      i0 = std::max(0, int(std::floor((x0 - 1) / ts))), i1 = std::min(tx - 1, int(std::floor((x1 + 1) / ts)));
      j0 = std::max(0, int(std::floor((y0 - 1) / ts))), j1 = std::min(ty - 1, int(std::floor((y1 + 1) / ts)));
    }
    bool seen = false;
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
      {
        tiles[std::size_t(j) * std::size_t(tx) + std::size_t(i)].Blocks.push_back(b);
        seen = true;
      }
    total.BlocksVisible += seen;
  }

  // Per tile: visibility order and the tree's arrival counters.
  tbb::concurrent_priority_queue<Task> queue;
  std::uint32_t order = 0;
  for (std::uint32_t t = 0; t < tiles.size(); ++t)
  {
    TileWork& tile = tiles[t];
    std::stable_sort(tile.Blocks.begin(), tile.Blocks.end(), [&](std::uint32_t a, std::uint32_t b) {
      return manhattan(Blocks.Blocks[a]) < manhattan(Blocks.Blocks[b]);
    });
    const std::size_t n = tile.Blocks.size();
    tile.Images.resize(n);
    tile.Empty.assign(n, 0);
    std::size_t nodes = 0;
    for (std::size_t width = n; ; width = (width + 1) / 2)
    {
      tile.LevelOffset.push_back(nodes);
      nodes += width;
      if (width <= 1)
        break;
    }
    tile.Arrivals.reset(new std::atomic<int>[std::max<std::size_t>(1, nodes)]);
    for (std::size_t k = 0; k < nodes; ++k)
      tile.Arrivals[k] = 0;
    for (std::uint32_t pos = 0; pos < n; ++pos)
      queue.push({ options.PriorityScheduling ? manhattan(Blocks.Blocks[tile.Blocks[pos]]) : double(order), order, t, pos });
    ++order;
  }

  std::atomic<std::uint64_t> samples{ 0 }, nanSamples{ 0 }, gradients{ 0 }, tasks{ 0 }, cancelled{ 0 }, composites{ 0 };
  const bool tracing = !options.TraceFile.empty();
  const auto frameStart = std::chrono::steady_clock::now();
  tbb::enumerable_thread_specific<std::vector<TraceEvent>> trace;
  auto now = [&] { return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - frameStart).count(); };
  auto record = [&](const char* kind, double start, std::uint32_t block, std::uint32_t tile) {
    if (tracing)
      trace.local().push_back({ kind, start, now() - start, tbb::this_task_arena::current_thread_index(), block, tile });
  };
  VolumeImage image;
  image.Width = camera.Width, image.Height = camera.Height;
  image.Rgba.assign(std::size_t(4) * std::size_t(camera.Width) * std::size_t(camera.Height), 0.f);
  image.Depth.assign(std::size_t(camera.Width) * std::size_t(camera.Height), std::numeric_limits<float>::infinity());

  // A leaf is done (rendered, or cancelled and empty): climb the tree. At
  // each level the second of a node's two inputs to arrive composites them
  // (front over back) into the front one's image.
  auto finish = [&](TileWork& tile, std::size_t pos, std::uint32_t tileIndex) {
    std::size_t width = tile.Blocks.size(), index = pos;
    for (std::size_t level = 0; width > 1; ++level, width = (width + 1) / 2, index /= 2)
    {
      const std::size_t parent = index / 2, first = parent * 2, second = first + 1;
      const std::size_t span = std::size_t(1) << level;
      if (second < width)
      {
        std::atomic<int>& arrivals = tile.Arrivals[tile.LevelOffset[level + 1] + parent];
        if (arrivals.fetch_add(1) == 0)
          return; // the other input is not there yet
        // Both inputs of this node are in: positions first*span (front) and second*span.
        const std::size_t front = first * span, back = second * span;
        if (tile.Empty[front])
        {
          std::swap(tile.Images[front], tile.Images[back]);
          tile.Empty[front] = tile.Empty[back];
        }
        else if (!tile.Empty[back])
        {
          const double start = tracing ? now() : 0;
          tile.Images[front]->Over(*tile.Images[back]);
          composites.fetch_add(1);
          record("composite", start, tile.Blocks[back], tileIndex);
        }
        tile.Images[back].reset();
        tile.Empty[back] = 1;
      }
      // The node covering [0, (first + 2) * span) is complete: the front
      // part of the tile. Opaque there? Then everything behind is hidden.
      const std::size_t front = first * span;
      if (options.OpacityCulling && front == 0 && !tile.Empty[0] &&
        tile.Images[0]->Saturated(options.CullingOpacity))
      {
        std::size_t covered = std::min(width, second + 1) * span, expected = SIZE_MAX;
        tile.Cancelled.compare_exchange_strong(expected, covered);
      }
      index = first;
    }
    // The root is complete: the tile's image.
    if (!tile.Empty[0])
    {
      const TileImage& img = *tile.Images[0];
      for (int y = 0; y < img.Height; ++y)
        for (int x = 0; x < img.Width; ++x)
        {
          const std::size_t src = std::size_t(y) * std::size_t(img.Width) + std::size_t(x);
          const std::size_t dst = std::size_t(img.Y0 + y) * std::size_t(camera.Width) + std::size_t(img.X0 + x);
          std::copy(&img.Rgba[4 * src], &img.Rgba[4 * src] + 4, &image.Rgba[4 * dst]);
          image.Depth[dst] = img.Depth[src];
        }
    }
  };

  auto worker = [&] {
    Task task;
    VolumeCounters mine;
    while (queue.try_pop(task))
    {
      TileWork& tile = tiles[task.Tile];
      if (task.Position >= tile.Cancelled.load())
      {
        cancelled.fetch_add(1);
        tile.Empty[task.Position] = 1;
        finish(tile, task.Position, task.Tile);
        continue;
      }
      const double start = tracing ? now() : 0;
      auto img = std::make_unique<TileImage>();
      img->Reset(tile.X0, tile.Y0, tile.W, tile.H);
      caster.Render(camera, frame, Blocks.Blocks[tile.Blocks[task.Position]], *img, mine);
      tasks.fetch_add(1);
      record("render", start, tile.Blocks[task.Position], task.Tile);
      if (task.Position >= tile.Cancelled.load())
        tile.Empty[task.Position] = 1; // finished after its tile saturated: ignored
      else
        tile.Images[task.Position] = std::move(img);
      finish(tile, task.Position, task.Tile);
    }
    samples.fetch_add(mine.Samples);
    nanSamples.fetch_add(mine.NanSamples);
    gradients.fetch_add(mine.GradientEvaluations);
  };
  tbb::task_group group;
  const int workers = std::max(1, tbb::this_task_arena::max_concurrency());
  for (int w = 0; w < workers; ++w)
    group.run(worker);
  group.wait();

  if (tracing)
  {
    std::ofstream out(options.TraceFile);
    if (!out)
      throw std::runtime_error("cannot write the task trace " + options.TraceFile);
    out << "{\"traceEvents\": [";
    bool first = true;
    for (const auto& events : trace)
      for (const TraceEvent& e : events)
      {
        out << (first ? "\n" : ",\n") << "{\"name\": \"" << e.Kind << " block " << e.Block << " tile " << e.Tile
            << "\", \"cat\": \"" << e.Kind << "\", \"ph\": \"X\", \"ts\": " << e.Start << ", \"dur\": "
            << e.Duration << ", \"pid\": " << options.Rank << ", \"tid\": " << e.Thread
            << ", \"args\": {\"block\": " << e.Block << ", \"tile\": " << e.Tile << "}}";
        first = false;
      }
    out << "\n], \"displayTimeUnit\": \"ms\"}\n";
  }
  if (counters)
  {
    *counters = total;
    counters->RenderTasks = tasks;
    counters->RenderTasksCancelled = cancelled;
    counters->Samples = samples;
    counters->NanSamples = nanSamples;
    counters->GradientEvaluations = gradients;
    counters->CompositeSteps = composites;
  }
  return image;
}

} // namespace raysuite::tv
