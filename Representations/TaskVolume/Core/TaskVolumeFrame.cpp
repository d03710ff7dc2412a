// SPDX-License-Identifier: BSD-3-Clause
#include "TaskVolumeFrame.h"

#include "BoxVisibilityOrder.h"
#include "MacroCells.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace raysuite::tv
{
namespace
{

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
    std::memcpy(bytes.data() + sizeof h + 4 * sizeof(float) * pixels, image->Depth.data(),
      sizeof(float) * pixels);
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

TaskVolumeFrame::TaskVolumeFrame(
  const FrameInputs& in, TaskVolumeRenderer::FrameMemory::Buffers& held, VolumeImage& image)
  : In(in)
  , Options(in.Options)
  , Camera(in.Camera)
  , View(in.Camera.MakeFrame())
  , Held(held)
  , Image(image)
  , Rank(in.Ranks ? in.Ranks->Rank() : 0)
  , Size(in.Ranks ? in.Ranks->Size() : 1)
  , All(held.All)
  , Grid{ std::int64_t(in.Blocks.Blocks.size()), {}, {} }
  , Footprint(held.Footprint)
  , Tracing(!in.Options.TraceFile.empty())
  , FrameStart(std::chrono::steady_clock::now())
{
}

VolumeCounters TaskVolumeFrame::Render()
{
  SummarizeBlocks();
  MakeCasters();
  LocateTheEye();
  MakeTiles();
  AssignBlocksToTiles();
  QueueTasks();
  PrepareImage();
  MakeHandlers();
  if (In.Ranks)
    RunOverRanks();
  else
    RunInOneProcess();
  if (Rank == 0)
    ClearUncovered();
  if (Tracing)
    WriteTrace();
  return Totals();
}

// ---- 1. Blocks --------------------------------------------------------------

void TaskVolumeFrame::SummarizeBlocks()
{
  for (int a = 0; a < 3; ++a)
    Grid.Origin[a] = In.Volume.Origin[a], Grid.Spacing[a] = In.Volume.Spacing[a];
  std::vector<BlockSummary>& mine = In.Ranks ? Held.Mine : All;
  SummarizeLocalBlocks(mine);
  if (In.Ranks)
    GatherSummaries(mine);
  for (const BlockSummary& s : All)
    for (int a = 0; a < 3; ++a)
      WholeCells[a] = std::max(WholeCells[a], s.EndCell[a]);
}

void TaskVolumeFrame::SummarizeLocalBlocks(std::vector<BlockSummary>& mine) const
{
  const ScalarVolume& volume = In.Volume;
  mine.resize(In.Blocks.Blocks.size());
  const MacroCells* macro = In.Bricks || !Options.SkipEmptyBlocks ? nullptr : Options.Ray.Leap;
  std::vector<std::uint8_t> transparent;
  if (macro && !macro->Min.empty())
  {
    if (macro->Dims != volume.Dims)
      throw std::invalid_argument("macro cells of another volume");
    transparent = macro->Transparent(In.Tf);
  }
  tbb::parallel_for(std::size_t(0), mine.size(),
    [&](std::size_t b)
    {
      const auto& block = In.Blocks.Blocks[b];
      BlockSummary& s = mine[b];
      s.Rank = Rank, s.LocalId = std::int32_t(b), s.Min = block.Min, s.Max = block.Max,
      s.Hidden = 0;
      for (int a = 0; a < 3; ++a)
      {
        s.Index[a] = block.Index[a], s.Low[a] = block.Low[a], s.High[a] = block.High[a];
        s.VisibleLow[a] = block.Low[a], s.VisibleHigh[a] = block.High[a];
        s.EndCell[a] =
          (In.Bricks ? In.Bricks->Volume(b).Offset[a] : volume.Offset[a]) + block.Cell1[a];
      }
      std::array<std::int64_t, 3> lo{}, hi{};
      if (!transparent.empty() && block.Min <= block.Max &&
        !In.Tf.Transparent(block.Min, block.Max))
      {
        if (!macro->VisibleCells(transparent, block.Cell0, block.Cell1, lo, hi))
          s.Hidden = 1;
        else
          for (int a = 0; a < 3; ++a)
          {
            // As BlockRayCaster's box of the same cells.
            s.VisibleLow[a] =
              volume.Origin[a] + volume.Spacing[a] * double(volume.Offset[a] + lo[a]);
            s.VisibleHigh[a] = volume.Origin[a] +
              volume.Spacing[a] * double(volume.Offset[a] + std::min(hi[a], volume.Dims[a] - 1));
          }
      }
    });
}

void TaskVolumeFrame::GatherSummaries(const std::vector<BlockSummary>& mine)
{
  const RankSummary own = Grid;
  std::vector<RankSummary> grids(static_cast<std::size_t>(Size));
  MPI_Allgather(&own, sizeof own, MPI_BYTE, grids.data(), sizeof own, MPI_BYTE, In.Ranks->Comm());
  std::vector<int> counts(static_cast<std::size_t>(Size)), offsets(static_cast<std::size_t>(Size));
  std::size_t total = 0;
  for (int r = 0; r < Size; ++r)
  {
    if (grids[std::size_t(r)].Blocks > 0 && total == 0)
      Grid = grids[std::size_t(r)]; // the grid of the first rank with data
    counts[std::size_t(r)] = int(grids[std::size_t(r)].Blocks * std::int64_t(sizeof(BlockSummary)));
    offsets[std::size_t(r)] = int(total * sizeof(BlockSummary));
    total += std::size_t(grids[std::size_t(r)].Blocks);
  }
  All.resize(total);
  MPI_Allgatherv(mine.data(), int(mine.size() * sizeof(BlockSummary)), MPI_BYTE, All.data(),
    counts.data(), offsets.data(), MPI_BYTE, In.Ranks->Comm());
}

std::unique_ptr<BlockRayCaster> TaskVolumeFrame::MakeCaster(const ScalarVolume& v) const
{
  RayCastOptions ray = Options.Ray;
  if (In.Bricks)
    ray.Leap = nullptr; // macro cells are of a volume in memory, not of bricks
  return std::make_unique<BlockRayCaster>(v, In.Tf, ray, &WholeCells, &Table);
}

void TaskVolumeFrame::MakeCasters()
{
  // One caster for the volume in memory; offline one per brick, made once
  // it is loaded (all sharing one table).
  Table = In.Tf.ForStep(Options.Ray.SampleDistance);
  BrickCasters.resize(In.Bricks ? In.Blocks.Blocks.size() : 0);
  if (!In.Bricks)
    InMemory = MakeCaster(In.Volume);
  else
    for (std::size_t b = 0; b < BrickCasters.size(); ++b)
      if (In.Bricks->Loaded(b))
        BrickCasters[b] = MakeCaster(In.Bricks->Volume(b));
}

// ---- 2. The eye -------------------------------------------------------------

void TaskVolumeFrame::LocateTheEye()
{
  // The camera in global block coordinates (for parallel projection: far
  // behind the image plane), and the ranks' pieces in BSP order.
  std::array<double, 3> eye{};
  for (int a = 0; a < 3; ++a)
    eye[a] = Camera.Parallel
      ? Camera.Position[a] - 1e6 * View.Forward[a] * (Grid.Spacing[a] * double(WholeCells[a]) + 1)
      : Camera.Position[a];
  for (int a = 0; a < 3; ++a)
  {
    const double g =
      std::floor((eye[a] - Grid.Origin[a]) / (Grid.Spacing[a] * double(In.Blocks.BlockSize)));
    EyeBlock[a] = std::int64_t(std::clamp(g, -1e15, 1e15));
  }
  RankPosition.assign(std::size_t(Size), 0);
  if (!In.Ranks)
    return;
  std::vector<AxisBox> boxes;
  std::vector<int> boxRank;
  for (int r = 0; r < Size; ++r)
  {
    AxisBox box{ { INFINITY, INFINITY, INFINITY }, { -INFINITY, -INFINITY, -INFINITY } };
    bool any = false;
    for (const BlockSummary& s : All)
      if (s.Rank == r)
        for (int a = 0; a < 3; ++a, any = true)
          box.Low[a] = std::min(box.Low[a], s.Low[a]),
          box.High[a] = std::max(box.High[a], s.High[a]);
    if (any)
      boxes.push_back(box), boxRank.push_back(r);
  }
  const std::vector<int> order = BoxVisibilityOrder(boxes, eye);
  for (std::size_t k = 0; k < order.size(); ++k)
    RankPosition[std::size_t(boxRank[std::size_t(order[k])])] = int(k);
}

double TaskVolumeFrame::Manhattan(const BlockSummary& b) const
{
  double m = 0;
  for (int a = 0; a < 3; ++a)
    m += std::abs(double(b.Index[a] - EyeBlock[a]));
  return m;
}

// ---- 3. Tiles and their blocks ----------------------------------------------

void TaskVolumeFrame::MakeTiles()
{
  const int ts = Options.TileSize;
  TilesX = (Camera.Width + ts - 1) / ts, TilesY = (Camera.Height + ts - 1) / ts;
  Tiles = std::vector<TileCompositingTree>(std::size_t(TilesX) * std::size_t(TilesY));
  for (int j = 0; j < TilesY; ++j)
    for (int i = 0; i < TilesX; ++i)
    {
      TileCompositingTree& t = Tiles[std::size_t(j) * std::size_t(TilesX) + std::size_t(i)];
      t.X0 = i * ts, t.Y0 = j * ts;
      t.Width = std::min(ts, Camera.Width - t.X0), t.Height = std::min(ts, Camera.Height - t.Y0);
    }
}

bool TaskVolumeFrame::ScreenRectangle(
  const BlockSummary& block, double& x0, double& x1, double& y0, double& y1) const
{
  x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (int c = 0; c < 8; ++c)
  {
    double rel[3];
    for (int a = 0; a < 3; ++a)
      rel[a] = ((c >> a & 1) ? block.VisibleHigh[a] : block.VisibleLow[a]) - Camera.Position[a];
    const double z = rel[0] * View.Forward[0] + rel[1] * View.Forward[1] + rel[2] * View.Forward[2];
    const double u = rel[0] * View.Right[0] + rel[1] * View.Right[1] + rel[2] * View.Right[2];
    const double v = rel[0] * View.Up[0] + rel[1] * View.Up[1] + rel[2] * View.Up[2];
    if (!Camera.Parallel && z <= 1e-9)
      return false; // the block reaches behind the eye
    double px, py;
    Camera.PlaneToPixel(View, Camera.Parallel ? u : u / z, Camera.Parallel ? v : v / z, px, py);
    x0 = std::min(x0, px), x1 = std::max(x1, px), y0 = std::min(y0, py), y1 = std::max(y1, py);
  }
  return true;
}

void TaskVolumeFrame::AssignBlocksToTiles()
{
  const int ts = Options.TileSize;
  Footprint.assign(All.size(), { 0, Camera.Width, 0, Camera.Height });
  for (std::uint32_t b = 0; b < All.size(); ++b)
  {
    const BlockSummary& block = All[b];
    const bool local = block.Rank == Rank;
    if (Options.SkipEmptyBlocks &&
      (!(block.Min <= block.Max) || block.Hidden || In.Tf.Transparent(block.Min, block.Max)))
    {
      Total.BlocksSkippedEmpty += local;
      continue;
    }
    double x0, x1, y0, y1;
    int i0 = 0, i1 = TilesX - 1, j0 = 0, j1 = TilesY - 1;
    if (ScreenRectangle(block, x0, x1, y0, y1))
    {
      // One pixel of margin: a pixel centre on the rectangle's edge.
      i0 = std::max(0, int(std::floor((x0 - 1) / ts))),
      i1 = std::min(TilesX - 1, int(std::floor((x1 + 1) / ts)));
      j0 = std::max(0, int(std::floor((y0 - 1) / ts))),
      j1 = std::min(TilesY - 1, int(std::floor((y1 + 1) / ts)));
      // Pixel centres at x + 0.5: one pixel of margin as for the tiles.
      Footprint[b] = { int(std::clamp(std::floor(x0 - 1), 0.0, double(Camera.Width))),
        int(std::clamp(std::ceil(x1 + 1), 0.0, double(Camera.Width))),
        int(std::clamp(std::floor(y0 - 1), 0.0, double(Camera.Height))),
        int(std::clamp(std::ceil(y1 + 1), 0.0, double(Camera.Height))) };
    }
    bool seen = false;
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
      {
        Tiles[std::size_t(j) * std::size_t(TilesX) + std::size_t(i)].Blocks.push_back(b);
        seen = true;
      }
    Total.BlocksVisible += local && seen;
  }
}

// ---- 4. Tasks ---------------------------------------------------------------

void TaskVolumeFrame::QueueTasks()
{
  Waiting.resize(In.Bricks ? In.Blocks.Blocks.size() : 0);
  std::uint32_t order = 0;
  for (std::uint32_t t = 0; t < Tiles.size(); ++t)
  {
    TileCompositingTree& tile = Tiles[t];
    std::stable_sort(tile.Blocks.begin(), tile.Blocks.end(),
      [&](std::uint32_t a, std::uint32_t b)
      {
        const double ma = Manhattan(All[a]), mb = Manhattan(All[b]);
        if (ma != mb)
          return ma < mb;
        return RankPosition[std::size_t(All[a].Rank)] < RankPosition[std::size_t(All[b].Rank)];
      });
    tile.Owner.resize(tile.Blocks.size());
    for (std::size_t p = 0; p < tile.Blocks.size(); ++p)
      tile.Owner[p] = All[tile.Blocks[p]].Rank;
    tile.Build();
    if (tile.Size() == 0)
      continue;
    Expected += tile.ExpectedMessages(Rank) + (Rank == 0 && tile.Owner[0] != 0);
    for (std::uint32_t pos = 0; pos < tile.Size(); ++pos)
      if (tile.Owner[pos] == Rank)
      {
        const Task task{ Options.PriorityScheduling ? Manhattan(All[tile.Blocks[pos]])
                                                    : double(order),
          order, t, pos };
        const std::size_t local = std::size_t(All[tile.Blocks[pos]].LocalId);
        if (In.Bricks && !In.Bricks->Loaded(local))
        {
          // Queued when its brick is in; the read goes first, as near as
          // its nearest task.
          if (Waiting[local].empty())
            ++IoTasks;
          Waiting[local].push_back(task);
        }
        else
          Queue.push(task);
        ++LocalTasks;
      }
    ++order;
  }
  for (std::uint32_t b = 0; b < Waiting.size(); ++b)
    if (!Waiting[b].empty())
    {
      double nearest = INFINITY;
      for (const Task& task : Waiting[b])
        nearest = std::min(nearest, task.Priority);
      Queue.push({ nearest - 0.5, 0, Task::IoTask, b });
    }
  Remaining = LocalTasks + IoTasks;
  Reading = IoTasks;
}

// ---- 5. Running the tasks ---------------------------------------------------

double TaskVolumeFrame::Now() const
{
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - FrameStart)
    .count();
}

void TaskVolumeFrame::Record(
  const char* kind, double start, std::uint32_t block, std::uint32_t tile)
{
  if (Tracing)
    Trace.local().push_back({ kind, start, Now() - start,
      // a thread outside the workers' arena (the idle-core helper): -2
      tbb::this_task_arena::current_thread_index(), block, tile });
}

void TaskVolumeFrame::PrepareImage()
{
  Image.Width = Camera.Width, Image.Height = Camera.Height;
  // Rank 0's picture is cleared only where no tile image lands, at the end
  // and on all threads (clearing it all first took 3 ms of a 1080p frame).
  Placed.assign(Rank == 0 ? Tiles.size() : 0, { 0, 0, 0, 0 });
  if (Rank == 0)
  {
    Image.Rgba.resize(std::size_t(4) * std::size_t(Camera.Width) * std::size_t(Camera.Height));
    Image.Depth.resize(std::size_t(Camera.Width) * std::size_t(Camera.Height));
  }
  else
    Image.Rgba.clear(), Image.Depth.clear();
  // Tile images are reused within the frame and, kept in the frame memory,
  // from frame to frame. Each has room for a whole tile, so any will do;
  // but not for tiles of more than 256^2 pixels (over 1.3 MB each, and a
  // frame holds many at once), whose images grow to what they need.
  const std::size_t wholeTile = std::size_t(std::min(Options.TileSize, Camera.Width)) *
    std::size_t(std::min(Options.TileSize, Camera.Height));
  TilePixels = wholeTile <= 256 * 256 ? wholeTile : 0;
  // So does every message buffer.
  LargestMessage = sizeof(MessageHeader) + 5 * sizeof(float) * TilePixels;
}

void TaskVolumeFrame::Place(std::uint32_t t, const TileImage& img)
{
  Placed[t] = { img.X0, img.Y0, img.Width, img.Height };
  for (int y = 0; y < img.Height; ++y)
  {
    const std::size_t src = std::size_t(y) * std::size_t(img.Width);
    const std::size_t dst =
      std::size_t(img.Y0 + y) * std::size_t(Camera.Width) + std::size_t(img.X0);
    std::copy_n(&img.Rgba[4 * src], 4 * std::size_t(img.Width), &Image.Rgba[4 * dst]);
    std::copy_n(&img.Depth[src], std::size_t(img.Width), &Image.Depth[dst]);
  }
}

std::unique_ptr<TileImage> TaskVolumeFrame::Acquire(int x0, int y0, int w, int h, bool blank)
{
  std::unique_ptr<TileImage> img = Held.Images.Take(TilePixels);
  blank ? img->Allocate(x0, y0, w, h) : img->Reset(x0, y0, w, h);
  return img;
}

void TaskVolumeFrame::Release(std::unique_ptr<TileImage> img)
{
  Held.Images.Give(std::move(img));
}

void TaskVolumeFrame::MakeHandlers()
{
  Exchange = In.Ranks ? std::make_unique<RankExchange>(*In.Ranks, Held.Messages) : nullptr;
  Handlers.resize(Tiles.size());
  for (std::uint32_t t = 0; t < Tiles.size(); ++t)
  {
    TileCompositingTree::Handlers& h = Handlers[t];
    h.Release = [this](std::unique_ptr<TileImage> img) { Release(std::move(img)); };
    h.Composite = [this, t](TileImage& front, const TileImage& back, std::uint32_t backBlock)
    {
      const double start = Tracing ? Now() : 0;
      front.Over(back);
      Composites.fetch_add(1);
      Record("composite", start, backBlock, t);
    };
    h.Send = [this, t](std::size_t level, std::size_t position)
    {
      TileCompositingTree& tl = Tiles[t];
      const TileImage* img = tl.Empty[position] ? nullptr : tl.Images[position].get();
      const double start = Tracing ? Now() : 0;
      const MessageHeader header{ MessageHeader::Input, t, std::uint32_t(level),
        std::uint32_t(position), std::uint32_t(!img || Blank(*img)) };
      Exchange->Post(tl.Owner[position - (std::size_t(1) << level)], RankExchange::Data,
        Pack(header, img, Exchange->Buffer(LargestMessage)));
      Record("send", start, tl.Blocks[position], t);
      if (tl.Images[position])
        Release(std::move(tl.Images[position]));
    };
    h.Complete = [this, t]
    {
      TileCompositingTree& tl = Tiles[t];
      const TileImage* img = tl.Empty[0] ? nullptr : tl.Images[0].get();
      if (Rank == 0)
      {
        if (img)
          Place(t, *img);
      }
      else
      {
        const double start = Tracing ? Now() : 0;
        const MessageHeader header{ MessageHeader::Finished, t, 0, 0,
          std::uint32_t(!img || Blank(*img)) };
        Exchange->Post(0, RankExchange::Data, Pack(header, img, Exchange->Buffer(LargestMessage)));
        Record("send", start, tl.Blocks[0], t);
      }
      if (tl.Images[0])
        Release(std::move(tl.Images[0]));
    };
    if (In.Ranks)
      h.Cancel = [this, t](std::size_t covered)
      {
        TileCompositingTree& tl = Tiles[t];
        std::vector<std::uint8_t> told(std::size_t(Size), 0);
        for (std::size_t p = covered; p < tl.Size(); ++p)
        {
          const int r = tl.Owner[p];
          if (r != Rank && !told[std::size_t(r)]++)
          {
            const MessageHeader header{ MessageHeader::Cancel, t, 0, std::uint32_t(covered), 1 };
            Exchange->Post(
              r, RankExchange::Hint, Pack(header, nullptr, Exchange->Buffer(LargestMessage)));
          }
        }
      };
  }
}

void TaskVolumeFrame::ReadBrick(const Task& task)
{
  // A brick whose every task is already hidden behind opaque tiles is
  // not read at all (its tasks are cancelled when they come up).
  bool needed = false;
  for (const Task& render : Waiting[task.Position])
    needed = needed || render.Position < Tiles[render.Tile].Cancelled.load();
  if (needed)
  {
    const double start = Tracing ? Now() : 0;
    BytesRead.fetch_add(In.Bricks->Load(task.Position));
    Loaded.fetch_add(1);
    BrickCasters[task.Position] = MakeCaster(In.Bricks->Volume(task.Position));
    Record("io", start, std::uint32_t(task.Position), Task::IoTask);
  }
  for (const Task& render : Waiting[task.Position])
    Queue.push(render);
  Reading.fetch_sub(1);
  Remaining.fetch_sub(1);
}

void TaskVolumeFrame::RenderBlock(const Task& task, VolumeCounters& mine)
{
  TileCompositingTree& tile = Tiles[task.Tile];
  if (task.Position >= tile.Cancelled.load())
  {
    Cancelled.fetch_add(1);
    tile.Empty[task.Position] = 1;
  }
  else
  {
    const double start = Tracing ? Now() : 0;
    // Only the part of the tile the block can reach.
    const auto& f = Footprint[tile.Blocks[task.Position]];
    const int x0 = std::max(tile.X0, f[0]), x1 = std::min(tile.X0 + tile.Width, f[1]);
    const int y0 = std::max(tile.Y0, f[2]), y1 = std::min(tile.Y0 + tile.Height, f[3]);
    // The caster writes every pixel of it: no clearing first.
    auto img = Acquire(x0, y0, x1 - x0, y1 - y0, true);
    const std::size_t local = std::size_t(All[tile.Blocks[task.Position]].LocalId);
    // Rays stop where the tile's complete front part is opaque enough.
    const std::shared_ptr<const FrontOpacity> front =
      Options.OpacityCulling ? tile.FrontFor(task.Position) : nullptr;
    (In.Bricks ? *BrickCasters[local] : *InMemory)
      .Render(Camera, View, In.Blocks.Blocks[local], *img, mine, nullptr, true, front.get());
    Tasks.fetch_add(1);
    Record("render", start, tile.Blocks[task.Position], task.Tile);
    if (task.Position >= tile.Cancelled.load())
    {
      tile.Empty[task.Position] = 1; // finished after its tile saturated: ignored
      Release(std::move(img));
    }
    else
      tile.Images[task.Position] = std::move(img);
  }
  tile.Arrive(0, task.Position, Rank, Handlers[task.Tile], Options.OpacityCulling,
    Options.Ray.EarlyTermination);
  Remaining.fetch_sub(1);
}

void TaskVolumeFrame::Process(const Task& task, VolumeCounters& mine)
{
  // One render task: its block's part of the tile, unless the tile is
  // already opaque in front of it; then up the tile's tree.
  if (task.Tile == Task::IoTask)
    ReadBrick(task);
  else
    RenderBlock(task, mine);
}

void TaskVolumeFrame::Work()
{
  // Until the queue is empty with no read outstanding (a read queues
  // render tasks when it is done).
  Task task;
  for (;;)
    if (Queue.try_pop(task))
      Process(task, ThreadCounters.local());
    else if (Reading.load() == 0)
      break;
    else
      std::this_thread::yield();
}

void TaskVolumeFrame::RunInOneProcess()
{
  tbb::task_arena arena(Options.Threads > 0 ? Options.Threads : tbb::task_arena::automatic);
  arena.execute(
    [this]
    {
      tbb::task_group group;
      for (int w = 1; w < tbb::this_task_arena::max_concurrency(); ++w)
        group.run([this] { Work(); });
      Work();
      group.wait();
    });
}

void TaskVolumeFrame::Receive(std::vector<char>& bytes)
{
  MessageHeader header;
  std::memcpy(&header, bytes.data(), sizeof header);
  if (header.Tile >= Tiles.size())
    throw std::runtime_error("task volume: a message for an unknown tile");
  TileCompositingTree& tile = Tiles[header.Tile];
  std::unique_ptr<TileImage> img;
  if (!header.Empty)
  {
    if (header.X0 < tile.X0 || header.Y0 < tile.Y0 || header.Width < 0 || header.Height < 0 ||
      header.X0 + header.Width > tile.X0 + tile.Width ||
      header.Y0 + header.Height > tile.Y0 + tile.Height)
      throw std::runtime_error("task volume: a tile message outside its tile");
    img = Acquire(header.X0, header.Y0, header.Width, header.Height, true); // all copied in below
    const std::size_t pixels = img->Depth.size();
    if (bytes.size() != sizeof header + 5 * sizeof(float) * pixels)
      throw std::runtime_error("task volume: a tile message of the wrong size");
    std::memcpy(img->Rgba.data(), bytes.data() + sizeof header, 4 * sizeof(float) * pixels);
    std::memcpy(img->Depth.data(), bytes.data() + sizeof header + 4 * sizeof(float) * pixels,
      sizeof(float) * pixels);
  }
  switch (header.MessageKind)
  {
    case MessageHeader::Input:
    {
      // Sender-initiated: the header says which step of ours this is.
      const std::size_t position = header.Position, level = header.StepsBefore;
      tile.Empty[position] = !img;
      tile.Images[position] = std::move(img);
      tile.Arrive(level, position >> level, Rank, Handlers[header.Tile], Options.OpacityCulling,
        Options.Ray.EarlyTermination);
      break;
    }
    case MessageHeader::Finished:
      if (img)
      {
        Place(header.Tile, *img);
        Release(std::move(img));
      }
      break;
    case MessageHeader::Cancel:
      tile.CancelFrom(header.Position);
      break;
    default:
      throw std::runtime_error("task volume: a message of an unknown kind");
  }
}

void TaskVolumeFrame::StartHelper(IdleCoreWorker& helper)
{
  helper.Start(
    [this]
    {
      Task task;
      VolumeCounters& mine = ThreadCounters.local();
      while (!(Queue.empty() && Reading.load() == 0))
      {
        // Tasks only once it has a core to itself, and until one of them
        // was interrupted (the core is wanted again).
        if (!IdleCoreWorker::KeptCoreFor(std::chrono::milliseconds(5)))
          continue;
        while (Queue.try_pop(task))
        {
          const auto wall = std::chrono::steady_clock::now();
          const auto cpu = IdleCoreWorker::ThreadTime();
          Process(task, mine);
          Helped.fetch_add(task.Tile != Task::IoTask);
          if ((std::chrono::steady_clock::now() - wall) - (IdleCoreWorker::ThreadTime() - cpu) >
            std::chrono::microseconds(500))
            break;
        }
      }
    });
}

void TaskVolumeFrame::RunOverRanks()
{
  // This thread alone talks MPI, between render tasks of its own (a
  // thread that only polled would share a core with a renderer and be
  // scheduled too late); the other threads render.
  const int threads = Options.Threads > 0 ? Options.Threads : In.Ranks->DefaultThreads();
  tbb::task_arena arena(threads);
  tbb::task_group group;
  auto receive = [this](int, RankExchange::Tag, std::vector<char>& bytes) { Receive(bytes); };
  IdleCoreWorker* helper = nullptr;
  if (Options.IdleCoreHelper && IdleCoreWorker::Available())
  {
    if (!Held.Helper)
      Held.Helper = std::make_unique<IdleCoreWorker>();
    helper = Held.Helper.get();
    StartHelper(*helper);
  }
  arena.execute(
    [&]
    {
      for (int w = 1; w < threads; ++w)
        group.run([this] { Work(); });
      Task task;
      // MPI is polled between tasks, but not after every one: a poll (two
      // probes and the sends' tests) cost about as much as the gaps of a
      // 1-rank frame between tasks, some 40 ms of a 2-rank 1080p frame.
      auto polled = std::chrono::steady_clock::now() - std::chrono::hours(1);
      std::chrono::microseconds idle(10); // doubled before the first wait: 20 us
      while (!(Remaining.load() == 0 && Exchange->DataReceived() == Expected))
      {
        const bool have = Queue.try_pop(task);
        const auto at = std::chrono::steady_clock::now();
        bool any = have;
        // Polled once per turn when the interval is up, or when there is
        // nothing to render (then it waits on MPI).
        if (!have || at - polled >= std::chrono::microseconds(100))
        {
          any = Exchange->Progress(receive) || any;
          polled = at;
        }
        if (have)
          Process(task, ThreadCounters.local());
        // Idle: waits longer the longer nothing comes (up to 1 ms), so that
        // the helpers on this core are not woken off it at every look.
        idle =
          any ? std::chrono::microseconds(20) : std::min(2 * idle, std::chrono::microseconds(1000));
        if (!any)
          std::this_thread::sleep_for(idle);
      }
      group.wait();
    });
  if (helper)
    helper->Wait();
  Exchange->Finish(receive);
}

// ---- 6. The end -------------------------------------------------------------

void TaskVolumeFrame::ClearUncovered()
{
  tbb::parallel_for(std::size_t(0), Tiles.size(),
    [this](std::size_t t)
    {
      const TileCompositingTree& tile = Tiles[t];
      const auto [px, py, pw, ph] = Placed[t];
      auto clear = [this](int y, int x0, int x1)
      {
        const std::size_t row = std::size_t(y) * std::size_t(Camera.Width);
        std::fill(
          &Image.Rgba[4 * (row + std::size_t(x0))], &Image.Rgba[4 * (row + std::size_t(x1))], 0.f);
        std::fill(&Image.Depth[row + std::size_t(x0)], &Image.Depth[row + std::size_t(x1)],
          std::numeric_limits<float>::infinity());
      };
      for (int y = tile.Y0; y < tile.Y0 + tile.Height; ++y)
        if (y >= py && y < py + ph)
          clear(y, tile.X0, px), clear(y, px + pw, tile.X0 + tile.Width);
        else
          clear(y, tile.X0, tile.X0 + tile.Width);
    });
}

void TaskVolumeFrame::WriteTrace() const
{
  // This rank's events; under MPI gathered to rank 0, one process per rank.
  std::ostringstream events;
  for (const auto& list : Trace)
    for (const TraceEvent& e : list)
      events << ",\n{\"name\": \"" << e.Kind << " block " << e.Block << " tile " << e.Tile
             << "\", \"cat\": \"" << e.Kind << "\", \"ph\": \"X\", \"ts\": " << e.Start
             << ", \"dur\": " << e.Duration << ", \"pid\": " << Rank << ", \"tid\": " << e.Thread
             << ", \"args\": {\"block\": " << e.Block << ", \"tile\": " << e.Tile << "}}";
  std::string text = events.str();
  if (In.Ranks)
  {
    int length = int(text.size());
    std::vector<int> lengths(static_cast<std::size_t>(Size)),
      offsets(static_cast<std::size_t>(Size), 0);
    MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, In.Ranks->Comm());
    std::string gathered;
    if (Rank == 0)
    {
      for (int r = 1; r < Size; ++r)
        offsets[std::size_t(r)] = offsets[std::size_t(r - 1)] + lengths[std::size_t(r - 1)];
      gathered.resize(std::size_t(offsets.back() + lengths.back()));
    }
    MPI_Gatherv(text.data(), length, MPI_CHAR, gathered.data(), lengths.data(), offsets.data(),
      MPI_CHAR, 0, In.Ranks->Comm());
    text.swap(gathered);
  }
  if (Rank == 0)
  {
    std::ofstream out(Options.TraceFile);
    if (!out)
      throw std::runtime_error("cannot write the task trace " + Options.TraceFile);
    out << "{\"traceEvents\": [" << (text.empty() ? text : text.substr(1))
        << "\n], \"displayTimeUnit\": \"ms\"}\n";
  }
}

VolumeCounters TaskVolumeFrame::Totals()
{
  VolumeCounters total = Total;
  for (const VolumeCounters& w : ThreadCounters)
  {
    total.Samples += w.Samples;
    total.NanSamples += w.NanSamples;
    total.GradientEvaluations += w.GradientEvaluations;
  }
  total.RenderTasks = Tasks;
  total.RenderTasksCancelled = Cancelled;
  total.CompositeSteps = Composites;
  total.BytesSent = Exchange ? Exchange->BytesSent() : 0;
  total.BlocksLoaded = Loaded;
  total.BytesRead = BytesRead;
  total.HelperTasks = Helped;
  if (In.Ranks)
  {
    std::uint64_t values[12] = { total.BlocksVisible, total.BlocksSkippedEmpty, total.RenderTasks,
      total.RenderTasksCancelled, total.Samples, total.NanSamples, total.GradientEvaluations,
      total.CompositeSteps, total.BytesSent, total.BlocksLoaded, total.BytesRead,
      total.HelperTasks };
    MPI_Allreduce(MPI_IN_PLACE, values, 12, MPI_UINT64_T, MPI_SUM, In.Ranks->Comm());
    total = { values[0], values[1], values[2], values[3], values[4], values[5], values[6],
      values[7], values[8], values[9], values[10], values[11] };
  }
  return total;
}

} // namespace raysuite::tv
