// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "BlockRayCaster.h"
#include "BrickFile.h"
#include "RankGroup.h"

#include <memory>
#include <string>
#include <vector>

namespace raysuite::tv
{

class TaskVolumeFrame;

struct TaskVolumeOptions
{
  int TileSize = 64;           ///< pixels per tile edge
  bool SkipEmptyBlocks = true; ///< block min/max against the transfer function
  /// Cancel the blocks behind a tile saturated at Ray.EarlyTermination,
  /// stop rays behind opaque pixels.
  bool OpacityCulling = true;
  bool PriorityScheduling = true; ///< pending render tasks nearest the camera first
  RayCastOptions Ray;
  /// When set: a Chrome trace (chrome://tracing, Perfetto) of every render
  /// and composite task of the frame, per thread (start, duration, block, tile).
  std::string TraceFile;
  /// Render threads of this rank; 0: the cores of the machine over its ranks.
  int Threads = 0;
  /// Over ranks: one more render thread per rank that runs only on a core
  /// nothing else wants (IdleCoreWorker), such as that of a rank waiting
  /// for the others.
  bool IdleCoreHelper = true;
};

/// The final image: premultiplied RGBA floats and first-significant depth
/// (on rank 0 only when rendered over several ranks: elsewhere Rgba and
/// Depth are empty).
struct VolumeImage
{
  int Width = 0, Height = 0;
  std::vector<float> Rgba, Depth;
};

/// Task-based volume rendering (thesis 5.3), in one process or over the
/// ranks of a RankGroup, each holding one piece of the volume: the image in
/// tiles, the volume in blocks of the global grid. Every rank learns every
/// block's box and value range (one allgather per frame) and builds, per
/// tile, the same list of visible non-empty blocks in visibility order:
/// Manhattan distance in global block coordinates from the camera's block
/// (a valid order for a grid of boxes), pieces of one block cut by rank
/// borders in the BSP order of the ranks' boxes. One render task per
/// (visible local block, tile), run by this rank's threads from one
/// priority queue (nearest first); per tile the images composite along a
/// TileCompositingTree across ranks, each step as soon as its inputs are
/// there. Once the front part of a tile is opaque, the tasks behind it are
/// cancelled on every rank (pending ones never run, running ones are
/// ignored). The rank holding a tile's front block completes it and sends
/// it to rank 0, which assembles the picture.
class TaskVolumeRenderer
{
public:
  /// The buffers of a frame (block summaries, footprints, tile images,
  /// message buffers), for a caller that renders frame after frame to keep
  /// and pass in: the next frame reuses their pages. New pages cost a fault
  /// each 4 KiB, some 10 us on these machines: 3,000 faults, 30 ms, of a
  /// 512^3 frame at 1080p. One frame at a time uses it.
  class FrameMemory
  {
  public:
    FrameMemory();
    ~FrameMemory();

  private:
    friend class TaskVolumeRenderer;
    friend class TaskVolumeFrame;
    struct Buffers;
    std::unique_ptr<Buffers> Held;
  };

  /// ranks: null for one process; else collective (every rank calls Render
  /// with the same camera, options and transfer function).
  TaskVolumeRenderer(const ScalarVolume& volume, const VolumeBlocks& blocks,
    const TransferFunction& tf, const RankGroup* ranks = nullptr);
  /// Offline (thesis 5.5.2): the blocks are the cache's bricks, each read
  /// by an I/O task the first time a frame needs it; its render tasks are
  /// queued once it is in, so rendering overlaps the reading.
  TaskVolumeRenderer(
    BrickCache& bricks, const TransferFunction& tf, const RankGroup* ranks = nullptr);

  /// counters: the totals over all ranks.
  VolumeImage Render(const PixelCamera& camera, const TaskVolumeOptions& options,
    VolumeCounters* counters = nullptr) const;
  /// The same into image, whose memory is reused: a caller that keeps it
  /// between frames saves the page faults of a new 1080p picture (about
  /// 40 MB, some 100 ms on these machines); so does memory for the rest.
  void Render(const PixelCamera& camera, const TaskVolumeOptions& options, VolumeImage& image,
    VolumeCounters* counters = nullptr, FrameMemory* memory = nullptr) const;

  /// The same picture by one block, one tile, one thread, no culling, one
  /// ray at a time (no packets): the reference the task renderer must match.
  static VolumeImage Reference(const ScalarVolume& volume, const TransferFunction& tf,
    const PixelCamera& camera, const RayCastOptions& options);

private:
  const ScalarVolume& Volume;
  const VolumeBlocks& Blocks;
  const TransferFunction& Tf;
  const RankGroup* Ranks;
  BrickCache* Bricks = nullptr;
};

} // namespace raysuite::tv
