// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "BlockRayCaster.h"

#include <string>
#include <vector>

namespace raysuite::tv
{

struct TaskVolumeOptions
{
  int TileSize = 64;                 ///< pixels per tile edge
  bool SkipEmptyBlocks = true;       ///< block min/max against the transfer function
  bool OpacityCulling = true;        ///< cancel the blocks behind a saturated tile
  float CullingOpacity = 0.99f;
  bool PriorityScheduling = true;    ///< pending render tasks nearest the camera first
  RayCastOptions Ray;
  /// When set: a Chrome trace (chrome://tracing, Perfetto) of every render
  /// and composite task of the frame, per thread (start, duration, block, tile).
  std::string TraceFile;
  int Rank = 0;                      ///< the trace's process id
};

/// The final image: premultiplied RGBA floats and first-significant depth.
struct VolumeImage
{
  int Width = 0, Height = 0;
  std::vector<float> Rgba, Depth;
};

/// Task-based volume rendering in one process (thesis 5.3): the image in
/// tiles, the volume in blocks; one render task per (visible, non-empty
/// block, tile), run by all threads from one priority queue (nearest block
/// first); per tile the block images composite along a binary tree over the
/// blocks in visibility order (Manhattan distance in block coordinates from
/// the camera's block, a valid order for a grid of boxes), each step as
/// soon as both of its inputs are done, no barrier between levels. Once the
/// front part of a tile's tree is opaque, the tasks behind it are cancelled
/// (pending ones never run, running ones are ignored).
class TaskVolumeRenderer
{
public:
  TaskVolumeRenderer(const ScalarVolume& volume, const VolumeBlocks& blocks, const TransferFunction& tf);

  VolumeImage Render(const VolumeCamera& camera, const TaskVolumeOptions& options,
    VolumeCounters* counters = nullptr) const;

  /// The same picture by one block, one tile, one thread, no culling: the
  /// reference the task renderer must match.
  static VolumeImage Reference(const ScalarVolume& volume, const TransferFunction& tf,
    const VolumeCamera& camera, const RayCastOptions& options);

private:
  const ScalarVolume& Volume;
  const VolumeBlocks& Blocks;
  const TransferFunction& Tf;
};

} // namespace raysuite::tv
