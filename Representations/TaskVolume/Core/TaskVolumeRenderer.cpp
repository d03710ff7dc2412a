// SPDX-License-Identifier: BSD-3-Clause
#include "TaskVolumeRenderer.h"

#include "MacroCells.h"

#include "BoxVisibilityOrder.h"
#include "IdleCoreWorker.h"
#include "RankExchange.h"
#include "TileCompositingTree.h"
#include "TileImagePool.h"

#include <tbb/concurrent_priority_queue.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <thread>

namespace raysuite::tv
{
namespace
{

/// What every rank learns of every block.
struct BlockSummary
{
  std::int32_t Rank, LocalId;
  std::int64_t Index[3], EndCell[3]; ///< global block coordinates; global cell after its last
  double Low[3], High[3];
  /// Space leaping: the box of the block's macro cells that are not
  /// transparent (its whole box without leaping), for its screen rectangle;
  /// Hidden: all of them transparent.
  double VisibleLow[3], VisibleHigh[3];
  float Min, Max;
  std::int32_t Hidden;
};

/// What every rank learns of every rank (the grid of an empty piece is unknown).
struct RankSummary
{
  std::int64_t Blocks;
  double Origin[3], Spacing[3];
};

/// Header of a message between ranks, followed by RGBA and depth floats
/// unless the image is empty.
struct MessageHeader
{
  enum Kind : std::int32_t
  {
    Input,    ///< the back input of a node: StepsBefore = its level
    Finished, ///< a complete tile, for rank 0
    Cancel    ///< positions from Position on are hidden
  };
  std::int32_t MessageKind;
  std::uint32_t Tile, StepsBefore, Position, Empty;
  std::int32_t X0 = 0, Y0 = 0, Width = 0, Height = 0; ///< the image's part of the tile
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
  std::uint32_t Tile, Position; ///< Tile == IoTask: read brick Position (a local block)
  static constexpr std::uint32_t IoTask = UINT32_MAX;
  bool operator<(const Task& o) const
  {
    // concurrent_priority_queue pops the largest: invert.
    return Priority != o.Priority ? Priority > o.Priority : Order > o.Order;
  }
};

/// Into bytes (a spent buffer of RankExchange, whose pages are in already).
std::vector<char> Pack(const MessageHeader& header, const TileImage* image, std::vector<char> bytes)
{
  const bool empty = !image || header.Empty;
  const std::size_t pixels = empty ? 0 : image->Depth.size();
  bytes.resize(sizeof(MessageHeader) + 5 * sizeof(float) * pixels);
  MessageHeader h = header;
  h.Empty = empty;
  if (!empty)
    h.X0 = image->X0, h.Y0 = image->Y0, h.Width = image->Width, h.Height = image->Height;
  std::memcpy(bytes.data(), &h, sizeof h);
  if (!empty)
  {
    std::memcpy(bytes.data() + sizeof h, image->Rgba.data(), 4 * sizeof(float) * pixels);
    std::memcpy(bytes.data() + sizeof h + 4 * sizeof(float) * pixels, image->Depth.data(), sizeof(float) * pixels);
  }
  return bytes;
}

/// Nothing drawn and nothing significant: sent as a header only.
bool Blank(const TileImage& image)
{
  for (std::size_t p = 0; p < image.Depth.size(); ++p)
    if (image.Rgba[4 * p + 3] != 0.f || image.Depth[p] < INFINITY)
      return false;
  return true;
}

} // namespace

struct TaskVolumeRenderer::FrameMemory::Buffers
{
  std::vector<BlockSummary> Mine, All;
  std::vector<std::array<int, 4>> Footprint;
  TileImagePool Images;
  RankExchange::Buffers Messages;
  std::unique_ptr<IdleCoreWorker> Helper; ///< made by the first frame over ranks that wants one
};

TaskVolumeRenderer::FrameMemory::FrameMemory()
  : Held(std::make_unique<Buffers>())
{
}

TaskVolumeRenderer::FrameMemory::~FrameMemory() = default;

TaskVolumeRenderer::TaskVolumeRenderer(
  const ScalarVolume& volume, const VolumeBlocks& blocks, const TransferFunction& tf, const RankGroup* ranks)
  : Volume(volume)
  , Blocks(blocks)
  , Tf(tf)
  , Ranks(ranks && ranks->Size() > 1 ? ranks : nullptr)
{
}

TaskVolumeRenderer::TaskVolumeRenderer(BrickCache& bricks, const TransferFunction& tf, const RankGroup* ranks)
  : Volume(bricks.Grid())
  , Blocks(bricks.Blocks())
  , Tf(tf)
  , Ranks(ranks && ranks->Size() > 1 ? ranks : nullptr)
  , Bricks(&bricks)
{
}

VolumeImage TaskVolumeRenderer::Reference(const ScalarVolume& volume, const TransferFunction& tf,
  const PixelCamera& camera, const RayCastOptions& options)
{
  const VolumeBlocks one(volume, std::max({ volume.Dims[0], volume.Dims[1], volume.Dims[2] }));
  RayCastOptions scalar = options;
  scalar.Packets = false; // one ray at a time: the reference of the packets too
  scalar.Leap = nullptr;   // and every sample taken
  const BlockRayCaster caster(volume, tf, scalar);
  const auto frame = camera.MakeFrame();
  TileImage tile;
  tile.Reset(0, 0, camera.Width, camera.Height);
  VolumeCounters ignored;
  if (!one.Blocks.empty())
    caster.Render(camera, frame, one.Blocks.front(), tile, ignored);
  return { camera.Width, camera.Height, std::move(tile.Rgba), std::move(tile.Depth) };
}

VolumeImage TaskVolumeRenderer::Render(const PixelCamera& camera, const TaskVolumeOptions& options,
  VolumeCounters* counters) const
{
  VolumeImage image;
  Render(camera, options, image, counters);
  return image;
}

void TaskVolumeRenderer::Render(const PixelCamera& camera, const TaskVolumeOptions& options, VolumeImage& image,
  VolumeCounters* counters, FrameMemory* memory) const
{
  std::optional<FrameMemory> own; // made only when the caller keeps none
  FrameMemory::Buffers& held = *(memory ? memory : &own.emplace())->Held;
  if (options.TileSize < 1)
    throw std::invalid_argument("tile size must be at least one pixel");
  const auto frame = camera.MakeFrame();
  const int rank = Ranks ? Ranks->Rank() : 0, size = Ranks ? Ranks->Size() : 1;

  // 1. Every block of every rank, and the grid they share.
  std::vector<BlockSummary>& all = held.All;
  RankSummary grid{ std::int64_t(Blocks.Blocks.size()), {}, {} };
  for (int a = 0; a < 3; ++a)
    grid.Origin[a] = Volume.Origin[a], grid.Spacing[a] = Volume.Spacing[a];
  {
    std::vector<BlockSummary>& mine = Ranks ? held.Mine : all;
    mine.resize(Blocks.Blocks.size());
    const MacroCells* macro = Bricks || !options.SkipEmptyBlocks ? nullptr : options.Ray.Leap;
    std::vector<std::uint8_t> transparent;
    if (macro && !macro->Min.empty())
    {
      if (macro->Dims != Volume.Dims)
        throw std::invalid_argument("macro cells of another volume");
      transparent = macro->Transparent(Tf);
    }
    tbb::parallel_for(std::size_t(0), mine.size(), [&](std::size_t b) {
      const auto& block = Blocks.Blocks[b];
      BlockSummary& s = mine[b];
      s.Rank = rank, s.LocalId = std::int32_t(b), s.Min = block.Min, s.Max = block.Max, s.Hidden = 0;
      for (int a = 0; a < 3; ++a)
      {
        s.Index[a] = block.Index[a], s.Low[a] = block.Low[a], s.High[a] = block.High[a];
        s.VisibleLow[a] = block.Low[a], s.VisibleHigh[a] = block.High[a];
        s.EndCell[a] = (Bricks ? Bricks->Volume(b).Offset[a] : Volume.Offset[a]) + block.Cell1[a];
      }
      std::array<std::int64_t, 3> lo{}, hi{};
      if (!transparent.empty() && block.Min <= block.Max && !Tf.Transparent(block.Min, block.Max))
      {
        if (!macro->VisibleCells(transparent, block.Cell0, block.Cell1, lo, hi))
          s.Hidden = 1;
        else
          for (int a = 0; a < 3; ++a)
          {
            // As BlockRayCaster's box of the same cells.
            s.VisibleLow[a] = Volume.Origin[a] + Volume.Spacing[a] * double(Volume.Offset[a] + lo[a]);
            s.VisibleHigh[a] =
              Volume.Origin[a] + Volume.Spacing[a] * double(Volume.Offset[a] + std::min(hi[a], Volume.Dims[a] - 1));
          }
      }
    });
    if (Ranks)
    {
      std::vector<RankSummary> grids(static_cast<std::size_t>(size));
      MPI_Allgather(&grid, sizeof grid, MPI_BYTE, grids.data(), sizeof grid, MPI_BYTE, Ranks->Comm());
      std::vector<int> counts(static_cast<std::size_t>(size)), offsets(static_cast<std::size_t>(size));
      std::size_t total = 0;
      for (int r = 0; r < size; ++r)
      {
        if (grids[std::size_t(r)].Blocks > 0 && total == 0)
          grid = grids[std::size_t(r)]; // the grid of the first rank with data
        counts[std::size_t(r)] = int(grids[std::size_t(r)].Blocks * std::int64_t(sizeof(BlockSummary)));
        offsets[std::size_t(r)] = int(total * sizeof(BlockSummary));
        total += std::size_t(grids[std::size_t(r)].Blocks);
      }
      all.resize(total);
      MPI_Allgatherv(mine.data(), int(mine.size() * sizeof(BlockSummary)), MPI_BYTE, all.data(), counts.data(),
        offsets.data(), MPI_BYTE, Ranks->Comm());
    }
  }
  std::array<std::int64_t, 3> wholeCells{ 1, 1, 1 };
  for (const BlockSummary& s : all)
    for (int a = 0; a < 3; ++a)
      wholeCells[a] = std::max(wholeCells[a], s.EndCell[a]);
  // One caster for the volume in memory; offline one per brick, made once
  // it is loaded (all sharing one table).
  const std::vector<std::array<float, 4>> table = Tf.ForStep(options.Ray.SampleDistance);
  std::unique_ptr<BlockRayCaster> inMemory;
  std::vector<std::unique_ptr<BlockRayCaster>> brickCasters(Bricks ? Blocks.Blocks.size() : 0);
  auto makeCaster = [&](const ScalarVolume& v) {
    RayCastOptions ray = options.Ray;
    if (Bricks)
      ray.Leap = nullptr; // macro cells are of a volume in memory, not of bricks
    return std::make_unique<BlockRayCaster>(v, Tf, ray, &wholeCells, &table);
  };
  if (!Bricks)
    inMemory = makeCaster(Volume);
  else
    for (std::size_t b = 0; b < brickCasters.size(); ++b)
      if (Bricks->Loaded(b))
        brickCasters[b] = makeCaster(Bricks->Volume(b));

  // 2. The camera in global block coordinates (for parallel projection: far
  // behind the image plane), and the ranks' pieces in BSP order.
  std::array<double, 3> eye{};
  for (int a = 0; a < 3; ++a)
    eye[a] = camera.Parallel
      ? camera.Position[a] - 1e6 * frame.Forward[a] * (grid.Spacing[a] * double(wholeCells[a]) + 1)
      : camera.Position[a];
  std::array<std::int64_t, 3> eyeBlock{};
  for (int a = 0; a < 3; ++a)
  {
    const double g = std::floor((eye[a] - grid.Origin[a]) / (grid.Spacing[a] * double(Blocks.BlockSize)));
    eyeBlock[a] = std::int64_t(std::clamp(g, -1e15, 1e15));
  }
  std::vector<int> rankPosition(std::size_t(size), 0);
  if (Ranks)
  {
    std::vector<AxisBox> boxes;
    std::vector<int> boxRank;
    for (int r = 0; r < size; ++r)
    {
      AxisBox box{ { INFINITY, INFINITY, INFINITY }, { -INFINITY, -INFINITY, -INFINITY } };
      bool any = false;
      for (const BlockSummary& s : all)
        if (s.Rank == r)
          for (int a = 0; a < 3; ++a, any = true)
            box.Low[a] = std::min(box.Low[a], s.Low[a]), box.High[a] = std::max(box.High[a], s.High[a]);
      if (any)
        boxes.push_back(box), boxRank.push_back(r);
    }
    const std::vector<int> order = BoxVisibilityOrder(boxes, eye);
    for (std::size_t k = 0; k < order.size(); ++k)
      rankPosition[std::size_t(boxRank[std::size_t(order[k])])] = int(k);
  }
  auto manhattan = [&](const BlockSummary& b) {
    double m = 0;
    for (int a = 0; a < 3; ++a)
      m += std::abs(double(b.Index[a] - eyeBlock[a]));
    return m;
  };

  // 3. The tiles, and the visible non-empty blocks of each from each
  // block's screen rectangle.
  const int ts = options.TileSize, tx = (camera.Width + ts - 1) / ts, ty = (camera.Height + ts - 1) / ts;
  std::vector<TileCompositingTree> tiles(std::size_t(tx) * std::size_t(ty));
  for (int j = 0; j < ty; ++j)
    for (int i = 0; i < tx; ++i)
    {
      TileCompositingTree& t = tiles[std::size_t(j) * std::size_t(tx) + std::size_t(i)];
      t.X0 = i * ts, t.Y0 = j * ts;
      t.Width = std::min(ts, camera.Width - t.X0), t.Height = std::min(ts, camera.Height - t.Y0);
    }
  VolumeCounters total;
  // Per block: the pixels [x0, x1) x [y0, y1) it can cover.
  std::vector<std::array<int, 4>>& footprint = held.Footprint;
  footprint.assign(all.size(), { 0, camera.Width, 0, camera.Height });
  for (std::uint32_t b = 0; b < all.size(); ++b)
  {
    const BlockSummary& block = all[b];
    const bool local = block.Rank == rank;
    if (options.SkipEmptyBlocks && (!(block.Min <= block.Max) || block.Hidden || Tf.Transparent(block.Min, block.Max)))
    {
      total.BlocksSkippedEmpty += local;
      continue;
    }
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    bool everywhere = false;
    for (int c = 0; c < 8; ++c)
    {
      double rel[3];
      for (int a = 0; a < 3; ++a)
        rel[a] = ((c >> a & 1) ? block.VisibleHigh[a] : block.VisibleLow[a]) - camera.Position[a];
      const double z = rel[0] * frame.Forward[0] + rel[1] * frame.Forward[1] + rel[2] * frame.Forward[2];
      const double u = rel[0] * frame.Right[0] + rel[1] * frame.Right[1] + rel[2] * frame.Right[2];
      const double v = rel[0] * frame.Up[0] + rel[1] * frame.Up[1] + rel[2] * frame.Up[2];
      if (!camera.Parallel && z <= 1e-9)
      {
        everywhere = true; // the block reaches behind the eye
        break;
      }
      double px, py;
      camera.PlaneToPixel(frame, camera.Parallel ? u : u / z, camera.Parallel ? v : v / z, px, py);
      x0 = std::min(x0, px), x1 = std::max(x1, px), y0 = std::min(y0, py), y1 = std::max(y1, py);
    }
    int i0 = 0, i1 = tx - 1, j0 = 0, j1 = ty - 1;
    if (!everywhere)
    {
      // One pixel of margin: a pixel centre on the rectangle's edge.
      i0 = std::max(0, int(std::floor((x0 - 1) / ts))), i1 = std::min(tx - 1, int(std::floor((x1 + 1) / ts)));
      j0 = std::max(0, int(std::floor((y0 - 1) / ts))), j1 = std::min(ty - 1, int(std::floor((y1 + 1) / ts)));
      // Pixel centres at x + 0.5: one pixel of margin as for the tiles.
      footprint[b] = { int(std::clamp(std::floor(x0 - 1), 0.0, double(camera.Width))),
        int(std::clamp(std::ceil(x1 + 1), 0.0, double(camera.Width))),
        int(std::clamp(std::floor(y0 - 1), 0.0, double(camera.Height))),
        int(std::clamp(std::ceil(y1 + 1), 0.0, double(camera.Height))) };
    }
    bool seen = false;
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
      {
        tiles[std::size_t(j) * std::size_t(tx) + std::size_t(i)].Blocks.push_back(b);
        seen = true;
      }
    total.BlocksVisible += local && seen;
  }

  // 4. Per tile: visibility order, owners, the tree; this rank's tasks.
  tbb::concurrent_priority_queue<Task> queue;
  std::size_t expected = 0, localTasks = 0, ioTasks = 0;
  std::vector<std::vector<Task>> waiting(Bricks ? Blocks.Blocks.size() : 0); ///< per unread brick
  std::uint32_t order = 0;
  for (std::uint32_t t = 0; t < tiles.size(); ++t)
  {
    TileCompositingTree& tile = tiles[t];
    std::stable_sort(tile.Blocks.begin(), tile.Blocks.end(), [&](std::uint32_t a, std::uint32_t b) {
      const double ma = manhattan(all[a]), mb = manhattan(all[b]);
      if (ma != mb)
        return ma < mb;
      return rankPosition[std::size_t(all[a].Rank)] < rankPosition[std::size_t(all[b].Rank)];
    });
    tile.Owner.resize(tile.Blocks.size());
    for (std::size_t p = 0; p < tile.Blocks.size(); ++p)
      tile.Owner[p] = all[tile.Blocks[p]].Rank;
    tile.Build();
    if (tile.Size() == 0)
      continue;
    expected += tile.ExpectedMessages(rank) + (rank == 0 && tile.Owner[0] != 0);
    for (std::uint32_t pos = 0; pos < tile.Size(); ++pos)
      if (tile.Owner[pos] == rank)
      {
        const Task task{ options.PriorityScheduling ? manhattan(all[tile.Blocks[pos]]) : double(order), order, t, pos };
        const std::size_t local = std::size_t(all[tile.Blocks[pos]].LocalId);
        if (Bricks && !Bricks->Loaded(local))
        {
          // Queued when its brick is in; the read goes first, as near as
          // its nearest task.
          if (waiting[local].empty())
            ++ioTasks;
          waiting[local].push_back(task);
        }
        else
          queue.push(task);
        ++localTasks;
      }
    ++order;
  }
  for (std::uint32_t b = 0; b < waiting.size(); ++b)
    if (!waiting[b].empty())
    {
      double nearest = INFINITY;
      for (const Task& task : waiting[b])
        nearest = std::min(nearest, task.Priority);
      queue.push({ nearest - 0.5, 0, Task::IoTask, b });
    }

  std::atomic<std::uint64_t> tasks{ 0 }, cancelled{ 0 }, composites{ 0 }, helped{ 0 };
  std::atomic<std::size_t> remaining{ localTasks + ioTasks }, reading{ ioTasks };
  std::atomic<std::uint64_t> loaded{ 0 }, bytesRead{ 0 };
  const bool tracing = !options.TraceFile.empty();
  const auto frameStart = std::chrono::steady_clock::now();
  tbb::enumerable_thread_specific<std::vector<TraceEvent>> trace;
  auto now = [&] { return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - frameStart).count(); };
  auto record = [&](const char* kind, double start, std::uint32_t block, std::uint32_t tile) {
    if (tracing)
      trace.local().push_back({ kind, start, now() - start,
        // a thread outside the workers' arena (the idle-core helper): -2
        tbb::this_task_arena::current_thread_index(), block, tile });
  };
  image.Width = camera.Width, image.Height = camera.Height;
  // Rank 0's picture is cleared only where no tile image lands, at the end
  // and on all threads (clearing it all first took 3 ms of a 1080p frame).
  std::vector<std::array<int, 4>> placed(rank == 0 ? tiles.size() : 0, { 0, 0, 0, 0 }); ///< x0, y0, w, h
  if (rank == 0)
  {
    image.Rgba.resize(std::size_t(4) * std::size_t(camera.Width) * std::size_t(camera.Height));
    image.Depth.resize(std::size_t(camera.Width) * std::size_t(camera.Height));
  }
  else
    image.Rgba.clear(), image.Depth.clear();
  auto place = [&](std::uint32_t t, const TileImage& img) {
    placed[t] = { img.X0, img.Y0, img.Width, img.Height };
    for (int y = 0; y < img.Height; ++y)
    {
      const std::size_t src = std::size_t(y) * std::size_t(img.Width);
      const std::size_t dst = std::size_t(img.Y0 + y) * std::size_t(camera.Width) + std::size_t(img.X0);
      std::copy_n(&img.Rgba[4 * src], 4 * std::size_t(img.Width), &image.Rgba[4 * dst]);
      std::copy_n(&img.Depth[src], std::size_t(img.Width), &image.Depth[dst]);
    }
  };

  // Tile images are reused within the frame and, kept in the frame memory,
  // from frame to frame. Each has room for a whole tile, so any will do;
  // but not for tiles of more than 256^2 pixels (over 1.3 MB each, and a
  // frame holds many at once), whose images grow to what they need.
  TileImagePool& pool = held.Images;
  const std::size_t wholeTile =
    std::size_t(std::min(options.TileSize, camera.Width)) * std::size_t(std::min(options.TileSize, camera.Height));
  const std::size_t tilePixels = wholeTile <= 256 * 256 ? wholeTile : 0;
  auto acquire = [&](int x0, int y0, int w, int h, bool blank = false) {
    std::unique_ptr<TileImage> img = pool.Take(tilePixels);
    blank ? img->Allocate(x0, y0, w, h) : img->Reset(x0, y0, w, h);
    return img;
  };
  auto release = [&](std::unique_ptr<TileImage> img) { pool.Give(std::move(img)); };

  // So does every message buffer.
  const std::size_t largest = sizeof(MessageHeader) + 5 * sizeof(float) * tilePixels;
  std::unique_ptr<RankExchange> exchange = Ranks ? std::make_unique<RankExchange>(*Ranks, held.Messages) : nullptr;
  std::vector<TileCompositingTree::Handlers> handlers(tiles.size());
  for (std::uint32_t t = 0; t < tiles.size(); ++t)
  {
    TileCompositingTree::Handlers& h = handlers[t];
    h.Release = release;
    h.Composite = [&, t](TileImage& front, const TileImage& back, std::uint32_t backBlock) {
      const double start = tracing ? now() : 0;
      front.Over(back);
      composites.fetch_add(1);
      record("composite", start, backBlock, t);
    };
    h.Send = [&, t](std::size_t level, std::size_t position) {
      TileCompositingTree& tl = tiles[t];
      const TileImage* img = tl.Empty[position] ? nullptr : tl.Images[position].get();
      const double start = tracing ? now() : 0;
      const MessageHeader header{ MessageHeader::Input, t, std::uint32_t(level), std::uint32_t(position),
        std::uint32_t(!img || Blank(*img)) };
      exchange->Post(tl.Owner[position - (std::size_t(1) << level)], RankExchange::Data,
        Pack(header, img, exchange->Buffer(largest)));
      record("send", start, tl.Blocks[position], t);
      if (tl.Images[position])
        release(std::move(tl.Images[position]));
    };
    h.Complete = [&, t] {
      TileCompositingTree& tl = tiles[t];
      const TileImage* img = tl.Empty[0] ? nullptr : tl.Images[0].get();
      if (rank == 0)
      {
        if (img)
          place(t, *img);
      }
      else
      {
        const double start = tracing ? now() : 0;
        const MessageHeader header{ MessageHeader::Finished, t, 0, 0, std::uint32_t(!img || Blank(*img)) };
        exchange->Post(0, RankExchange::Data, Pack(header, img, exchange->Buffer(largest)));
        record("send", start, tl.Blocks[0], t);
      }
      if (tl.Images[0])
        release(std::move(tl.Images[0]));
    };
    if (Ranks)
      h.Cancel = [&, t](std::size_t covered) {
        TileCompositingTree& tl = tiles[t];
        std::vector<std::uint8_t> told(std::size_t(size), 0);
        for (std::size_t p = covered; p < tl.Size(); ++p)
        {
          const int r = tl.Owner[p];
          if (r != rank && !told[std::size_t(r)]++)
          {
            const MessageHeader header{ MessageHeader::Cancel, t, 0, std::uint32_t(covered), 1 };
            exchange->Post(r, RankExchange::Hint, Pack(header, nullptr, exchange->Buffer(largest)));
          }
        }
      };
  }

  // One render task: its block's part of the tile, unless the tile is
  // already opaque in front of it; then up the tile's tree.
  auto process = [&](const Task& task, VolumeCounters& mine) {
    if (task.Tile == Task::IoTask)
    {
      // A brick whose every task is already hidden behind opaque tiles is
      // not read at all (its tasks are cancelled when they come up).
      bool needed = false;
      for (const Task& render : waiting[task.Position])
        needed = needed || render.Position < tiles[render.Tile].Cancelled.load();
      if (needed)
      {
        const double start = tracing ? now() : 0;
        bytesRead.fetch_add(Bricks->Load(task.Position));
        loaded.fetch_add(1);
        brickCasters[task.Position] = makeCaster(Bricks->Volume(task.Position));
        record("io", start, std::uint32_t(task.Position), Task::IoTask);
      }
      for (const Task& render : waiting[task.Position])
        queue.push(render);
      reading.fetch_sub(1);
      remaining.fetch_sub(1);
      return;
    }
    TileCompositingTree& tile = tiles[task.Tile];
    if (task.Position >= tile.Cancelled.load())
    {
      cancelled.fetch_add(1);
      tile.Empty[task.Position] = 1;
    }
    else
    {
      const double start = tracing ? now() : 0;
      // Only the part of the tile the block can reach.
      const auto& f = footprint[tile.Blocks[task.Position]];
      const int x0 = std::max(tile.X0, f[0]), x1 = std::min(tile.X0 + tile.Width, f[1]);
      const int y0 = std::max(tile.Y0, f[2]), y1 = std::min(tile.Y0 + tile.Height, f[3]);
      // The caster writes every pixel of it: no clearing first.
      auto img = acquire(x0, y0, x1 - x0, y1 - y0, true);
      const std::size_t local = std::size_t(all[tile.Blocks[task.Position]].LocalId);
      // Rays stop where the tile's complete front part is opaque enough.
      const std::shared_ptr<const FrontOpacity> front =
        options.OpacityCulling ? tile.FrontFor(task.Position) : nullptr;
      (Bricks ? *brickCasters[local] : *inMemory)
        .Render(camera, frame, Blocks.Blocks[local], *img, mine, nullptr, true, front.get());
      tasks.fetch_add(1);
      record("render", start, tile.Blocks[task.Position], task.Tile);
      if (task.Position >= tile.Cancelled.load())
      {
        tile.Empty[task.Position] = 1; // finished after its tile saturated: ignored
        release(std::move(img));
      }
      else
        tile.Images[task.Position] = std::move(img);
    }
    tile.Arrive(0, task.Position, rank, handlers[task.Tile], options.OpacityCulling, options.CullingOpacity);
    remaining.fetch_sub(1);
  };
  tbb::enumerable_thread_specific<VolumeCounters> work;
  auto worker = [&] {
    // Until the queue is empty with no read outstanding (a read queues
    // render tasks when it is done).
    Task task;
    for (;;)
      if (queue.try_pop(task))
        process(task, work.local());
      else if (reading.load() == 0)
        break;
      else
        std::this_thread::yield();
  };

  if (!Ranks)
  {
    tbb::task_arena arena(options.Threads > 0 ? options.Threads : tbb::task_arena::automatic);
    arena.execute([&] {
      tbb::task_group group;
      for (int w = 1; w < tbb::this_task_arena::max_concurrency(); ++w)
        group.run(worker);
      worker();
      group.wait();
    });
  }
  else
  {
    // This thread alone talks MPI, between render tasks of its own (a
    // thread that only polled would share a core with a renderer and be
    // scheduled too late); the other threads render.
    const int threads = options.Threads > 0 ? options.Threads : Ranks->DefaultThreads();
    tbb::task_arena arena(threads);
    tbb::task_group group;
    auto receive = [&](int, RankExchange::Tag, std::vector<char>& bytes) {
      MessageHeader header;
      std::memcpy(&header, bytes.data(), sizeof header);
      if (header.Tile >= tiles.size())
        throw std::runtime_error("task volume: a message for an unknown tile");
      TileCompositingTree& tile = tiles[header.Tile];
      std::unique_ptr<TileImage> img;
      if (!header.Empty)
      {
        if (header.X0 < tile.X0 || header.Y0 < tile.Y0 || header.Width < 0 || header.Height < 0 ||
          header.X0 + header.Width > tile.X0 + tile.Width || header.Y0 + header.Height > tile.Y0 + tile.Height)
          throw std::runtime_error("task volume: a tile message outside its tile");
        img = acquire(header.X0, header.Y0, header.Width, header.Height, true); // all copied in below
        const std::size_t pixels = img->Depth.size();
        if (bytes.size() != sizeof header + 5 * sizeof(float) * pixels)
          throw std::runtime_error("task volume: a tile message of the wrong size");
        std::memcpy(img->Rgba.data(), bytes.data() + sizeof header, 4 * sizeof(float) * pixels);
        std::memcpy(img->Depth.data(), bytes.data() + sizeof header + 4 * sizeof(float) * pixels, sizeof(float) * pixels);
      }
      switch (header.MessageKind)
      {
        case MessageHeader::Input:
        {
          // Sender-initiated: the header says which step of ours this is.
          const std::size_t position = header.Position, level = header.StepsBefore;
          tile.Empty[position] = !img;
          tile.Images[position] = std::move(img);
          tile.Arrive(level, position >> level, rank, handlers[header.Tile], options.OpacityCulling,
            options.CullingOpacity);
          break;
        }
        case MessageHeader::Finished:
          if (img)
          {
            place(header.Tile, *img);
            release(std::move(img));
          }
          break;
        case MessageHeader::Cancel:
          tile.CancelFrom(header.Position);
          break;
        default:
          throw std::runtime_error("task volume: a message of an unknown kind");
      }
    };
    IdleCoreWorker* helper = nullptr;
    if (options.IdleCoreHelper && IdleCoreWorker::Available())
    {
      if (!held.Helper)
        held.Helper = std::make_unique<IdleCoreWorker>();
      helper = held.Helper.get();
      helper->Start([&] {
        Task task;
        VolumeCounters& mine = work.local();
        while (!(queue.empty() && reading.load() == 0))
        {
          // Tasks only once it has a core to itself, and until one of them
          // was interrupted (the core is wanted again).
          if (!IdleCoreWorker::KeptCoreFor(std::chrono::milliseconds(5)))
            continue;
          while (queue.try_pop(task))
          {
            const auto wall = std::chrono::steady_clock::now();
            const auto cpu = IdleCoreWorker::ThreadTime();
            process(task, mine);
            helped.fetch_add(task.Tile != Task::IoTask);
            if ((std::chrono::steady_clock::now() - wall) - (IdleCoreWorker::ThreadTime() - cpu) >
              std::chrono::microseconds(500))
              break;
          }
        }
      });
    }
    arena.execute([&] {
      for (int w = 1; w < threads; ++w)
        group.run(worker);
      Task task;
      // MPI is polled between tasks, but not after every one: a poll (two
      // probes and the sends' tests) cost about as much as the gaps of a
      // 1-rank frame between tasks, some 40 ms of a 2-rank 1080p frame.
      auto polled = std::chrono::steady_clock::now() - std::chrono::hours(1);
      std::chrono::microseconds idle(10); // doubled before the first wait: 20 us
      while (!(remaining.load() == 0 && exchange->DataReceived() == expected))
      {
        const bool have = queue.try_pop(task);
        const auto at = std::chrono::steady_clock::now();
        bool any = have;
        // Polled once per turn when the interval is up, or when there is
        // nothing to render (then it waits on MPI).
        if (!have || at - polled >= std::chrono::microseconds(100))
        {
          any = exchange->Progress(receive) || any;
          polled = at;
        }
        if (have)
          process(task, work.local());
        // Idle: waits longer the longer nothing comes (up to 1 ms), so that
        // the helpers on this core are not woken off it at every look.
        idle = any ? std::chrono::microseconds(20) : std::min(2 * idle, std::chrono::microseconds(1000));
        if (!any)
          std::this_thread::sleep_for(idle);
      }
      group.wait();
    });
    if (helper)
      helper->Wait();
    exchange->Finish(receive);
  }

  if (rank == 0)
    tbb::parallel_for(std::size_t(0), tiles.size(), [&](std::size_t t) {
      const TileCompositingTree& tile = tiles[t];
      const auto [px, py, pw, ph] = placed[t];
      auto clear = [&](int y, int x0, int x1) {
        const std::size_t row = std::size_t(y) * std::size_t(camera.Width);
        std::fill(&image.Rgba[4 * (row + std::size_t(x0))], &image.Rgba[4 * (row + std::size_t(x1))], 0.f);
        std::fill(&image.Depth[row + std::size_t(x0)], &image.Depth[row + std::size_t(x1)],
          std::numeric_limits<float>::infinity());
      };
      for (int y = tile.Y0; y < tile.Y0 + tile.Height; ++y)
        if (y >= py && y < py + ph)
          clear(y, tile.X0, px), clear(y, px + pw, tile.X0 + tile.Width);
        else
          clear(y, tile.X0, tile.X0 + tile.Width);
    });
  if (tracing)
  {
    // This rank's events; under MPI gathered to rank 0, one process per rank.
    std::ostringstream events;
    for (const auto& list : trace)
      for (const TraceEvent& e : list)
        events << ",\n{\"name\": \"" << e.Kind << " block " << e.Block << " tile " << e.Tile << "\", \"cat\": \""
               << e.Kind << "\", \"ph\": \"X\", \"ts\": " << e.Start << ", \"dur\": " << e.Duration
               << ", \"pid\": " << rank << ", \"tid\": " << e.Thread << ", \"args\": {\"block\": " << e.Block
               << ", \"tile\": " << e.Tile << "}}";
    std::string text = events.str();
    if (Ranks)
    {
      int length = int(text.size());
      std::vector<int> lengths(static_cast<std::size_t>(size)), offsets(static_cast<std::size_t>(size), 0);
      MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, Ranks->Comm());
      std::string gathered;
      if (rank == 0)
      {
        for (int r = 1; r < size; ++r)
          offsets[std::size_t(r)] = offsets[std::size_t(r - 1)] + lengths[std::size_t(r - 1)];
        gathered.resize(std::size_t(offsets.back() + lengths.back()));
      }
      MPI_Gatherv(text.data(), length, MPI_CHAR, gathered.data(), lengths.data(), offsets.data(), MPI_CHAR, 0,
        Ranks->Comm());
      text.swap(gathered);
    }
    if (rank == 0)
    {
      std::ofstream out(options.TraceFile);
      if (!out)
        throw std::runtime_error("cannot write the task trace " + options.TraceFile);
      out << "{\"traceEvents\": [" << (text.empty() ? text : text.substr(1)) << "\n], \"displayTimeUnit\": \"ms\"}\n";
    }
  }
  for (const VolumeCounters& w : work)
  {
    total.Samples += w.Samples;
    total.NanSamples += w.NanSamples;
    total.GradientEvaluations += w.GradientEvaluations;
  }
  total.RenderTasks = tasks;
  total.RenderTasksCancelled = cancelled;
  total.CompositeSteps = composites;
  total.BytesSent = exchange ? exchange->BytesSent() : 0;
  total.BlocksLoaded = loaded;
  total.BytesRead = bytesRead;
  total.HelperTasks = helped;
  if (Ranks)
  {
    std::uint64_t values[12] = { total.BlocksVisible, total.BlocksSkippedEmpty, total.RenderTasks,
      total.RenderTasksCancelled, total.Samples, total.NanSamples, total.GradientEvaluations, total.CompositeSteps,
      total.BytesSent, total.BlocksLoaded, total.BytesRead, total.HelperTasks };
    MPI_Allreduce(MPI_IN_PLACE, values, 12, MPI_UINT64_T, MPI_SUM, Ranks->Comm());
    total = { values[0], values[1], values[2], values[3], values[4], values[5], values[6], values[7], values[8],
      values[9], values[10], values[11] };
  }
  if (counters)
    *counters = total;
}

} // namespace raysuite::tv
