// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// One frame of TaskVolumeRenderer::Render, phase by phase (internal to the
// Task Volume core). Each phase is a member function that says what it
// reads and what it writes; the state they share is the frame's, named
// below, where it was a 600-line function's locals captured by [&] lambdas.

#include "IdleCoreWorker.h"
#include "RankExchange.h"
#include "TaskVolumeRenderer.h"
#include "TileCompositingTree.h"
#include "TileImagePool.h"

#include <tbb/concurrent_priority_queue.h>
#include <tbb/enumerable_thread_specific.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

namespace raysuite::tv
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

struct TaskVolumeRenderer::FrameMemory::Buffers
{
  std::vector<BlockSummary> Mine, All;
  std::vector<std::array<int, 4>> Footprint;
  TileImagePool Images;
  RankExchange::Buffers Messages;
  std::unique_ptr<IdleCoreWorker> Helper; ///< made by the first frame over ranks that wants one
};

/// One task of the trace.
struct TraceEvent
{
  const char* Kind;
  double Start, Duration; // microseconds since the frame began
  int Thread;
  std::uint32_t Block, Tile;
};

/// One render task (a block's part of a tile) or I/O task (a brick's read).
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

/// The renderer's inputs to one frame.
struct FrameInputs
{
  const ScalarVolume& Volume;
  const VolumeBlocks& Blocks;
  const TransferFunction& Tf;
  const RankGroup* Ranks; ///< null: one process
  BrickCache* Bricks;     ///< null: the volume is in memory
  const PixelCamera& Camera;
  const TaskVolumeOptions& Options;
};

class TaskVolumeFrame
{
public:
  /// Throws std::invalid_argument for a degenerate camera.
  TaskVolumeFrame(
    const FrameInputs& in, TaskVolumeRenderer::FrameMemory::Buffers& held, VolumeImage& image);
  /// The phases in order; the frame's counters, summed over the ranks.
  VolumeCounters Render();

private:
  // 1. Blocks: All (every rank's block summaries) and Grid; WholeCells.
  void SummarizeBlocks();
  void SummarizeLocalBlocks(std::vector<BlockSummary>& mine) const;
  void GatherSummaries(const std::vector<BlockSummary>& mine);
  //    Casters: InMemory, or one per loaded brick (BrickCasters).
  std::unique_ptr<BlockRayCaster> MakeCaster(const ScalarVolume& v) const;
  void MakeCasters();
  // 2. The eye: EyeBlock, and the ranks' pieces in BSP order (RankPosition).
  void LocateTheEye();
  double Manhattan(const BlockSummary& b) const;
  // 3. Tiles, and per tile the visible non-empty blocks (Tiles[t].Blocks,
  //    Footprint, Total.BlocksVisible, Total.BlocksSkippedEmpty).
  void MakeTiles();
  void AssignBlocksToTiles();
  /// The block's screen rectangle in pixels; false: it reaches behind the eye.
  bool ScreenRectangle(
    const BlockSummary& block, double& x0, double& x1, double& y0, double& y1) const;
  // 4. Per tile the visibility order, owners and tree; this rank's tasks
  //    (Queue, Waiting, Expected, LocalTasks, IoTasks).
  void QueueTasks();
  // 5. Running the tasks: Image (rank 0), and the counters.
  void PrepareImage();
  void Place(std::uint32_t t, const TileImage& img);
  std::unique_ptr<TileImage> Acquire(int x0, int y0, int w, int h, bool blank = false);
  void Release(std::unique_ptr<TileImage> img);
  void MakeHandlers();
  void Process(const Task& task, VolumeCounters& mine);
  void ReadBrick(const Task& task);
  void RenderBlock(const Task& task, VolumeCounters& mine);
  void Work();
  void RunInOneProcess();
  void RunOverRanks();
  void StartHelper(IdleCoreWorker& helper);
  void Receive(std::vector<char>& bytes);
  // 6. The end: the picture's uncovered pixels cleared, the trace, totals.
  void ClearUncovered();
  void WriteTrace() const;
  VolumeCounters Totals();
  double Now() const;
  void Record(const char* kind, double start, std::uint32_t block, std::uint32_t tile);

  const FrameInputs& In;
  const TaskVolumeOptions& Options;
  const PixelCamera& Camera;
  const PixelCamera::Frame View;
  TaskVolumeRenderer::FrameMemory::Buffers& Held;
  VolumeImage& Image;
  const int Rank, Size;

  std::vector<BlockSummary>& All;
  RankSummary Grid;
  std::array<std::int64_t, 3> WholeCells{ 1, 1, 1 };
  std::vector<std::array<float, 4>> Table;
  std::unique_ptr<BlockRayCaster> InMemory;
  std::vector<std::unique_ptr<BlockRayCaster>> BrickCasters;

  std::array<std::int64_t, 3> EyeBlock{};
  std::vector<int> RankPosition;

  int TilesX = 0, TilesY = 0;
  std::vector<TileCompositingTree> Tiles;
  std::vector<std::array<int, 4>>&
    Footprint; ///< per block: the pixels [x0, x1) x [y0, y1) it can cover
  VolumeCounters Total;

  tbb::concurrent_priority_queue<Task> Queue;
  std::size_t Expected = 0, LocalTasks = 0, IoTasks = 0;
  std::vector<std::vector<Task>> Waiting; ///< per unread brick

  std::atomic<std::uint64_t> Tasks{ 0 }, Cancelled{ 0 }, Composites{ 0 }, Helped{ 0 };
  std::atomic<std::size_t> Remaining{ 0 }, Reading{ 0 };
  std::atomic<std::uint64_t> Loaded{ 0 }, BytesRead{ 0 };
  tbb::enumerable_thread_specific<VolumeCounters> ThreadCounters;
  const bool Tracing;
  const std::chrono::steady_clock::time_point FrameStart;
  tbb::enumerable_thread_specific<std::vector<TraceEvent>> Trace;

  std::vector<std::array<int, 4>> Placed; ///< per tile on rank 0: x0, y0, w, h of its image
  std::size_t TilePixels = 0, LargestMessage = 0;
  std::unique_ptr<RankExchange> Exchange;
  std::vector<TileCompositingTree::Handlers> Handlers;
};

} // namespace raysuite::tv
