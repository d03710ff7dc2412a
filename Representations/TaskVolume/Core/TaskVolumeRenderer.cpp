// SPDX-License-Identifier: BSD-3-Clause
#include "TaskVolumeRenderer.h"

#include "TaskVolumeFrame.h"

#include <algorithm>
#include <optional>
#include <stdexcept>

namespace raysuite::tv
{

TaskVolumeRenderer::FrameMemory::FrameMemory()
  : Held(std::make_unique<Buffers>())
{
}

TaskVolumeRenderer::FrameMemory::~FrameMemory() = default;

TaskVolumeRenderer::TaskVolumeRenderer(const ScalarVolume& volume, const VolumeBlocks& blocks,
  const TransferFunction& tf, const RankGroup* ranks)
  : Volume(volume)
  , Blocks(blocks)
  , Tf(tf)
  , Ranks(ranks && ranks->Size() > 1 ? ranks : nullptr)
{
}

TaskVolumeRenderer::TaskVolumeRenderer(
  BrickCache& bricks, const TransferFunction& tf, const RankGroup* ranks)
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
  scalar.Leap = nullptr;  // and every sample taken
  const BlockRayCaster caster(volume, tf, scalar);
  const auto frame = camera.MakeFrame();
  TileImage tile;
  tile.Reset(0, 0, camera.Width, camera.Height);
  VolumeCounters ignored;
  if (!one.Blocks.empty())
    caster.Render(camera, frame, one.Blocks.front(), tile, ignored);
  return { camera.Width, camera.Height, std::move(tile.Rgba), std::move(tile.Depth) };
}

VolumeImage TaskVolumeRenderer::Render(
  const PixelCamera& camera, const TaskVolumeOptions& options, VolumeCounters* counters) const
{
  VolumeImage image;
  Render(camera, options, image, counters);
  return image;
}

void TaskVolumeRenderer::Render(const PixelCamera& camera, const TaskVolumeOptions& options,
  VolumeImage& image, VolumeCounters* counters, FrameMemory* memory) const
{
  std::optional<FrameMemory> own; // made only when the caller keeps none
  FrameMemory::Buffers& held = *(memory ? memory : &own.emplace())->Held;
  if (options.TileSize < 1)
    throw std::invalid_argument("tile size must be at least one pixel");
  TaskVolumeOptions resolved = options;
  resolved.Ray.SampleDistance = SampleDistanceOf(options.Ray.SampleDistance, Volume.Spacing);
  const FrameInputs in{ Volume, Blocks, Tf, Ranks, Bricks, camera, resolved };
  const VolumeCounters total = TaskVolumeFrame(in, held, image).Render();
  if (counters)
    *counters = total;
}

} // namespace raysuite::tv
