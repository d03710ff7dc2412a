// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "FluidSurfaceRayCaster.h"
#include "OccluderGrid.h"
#include "RayCounters.h"
#include "ScreenTileBins.h"
#include "SpatialPartition.h"
#include "SurfaceShading.h"

#include <array>
#include <cstdint>
#include <vector>

namespace raysuite::fluid
{

/// A colour + depth image of the fluid surface, ready to be composited with
/// other geometry by depth.
struct SurfaceImage
{
  int Width = 0, Height = 0;
  /// RGBA8 with premultiplied alpha (255 where an opaque surface was hit,
  /// 0 where none was), to be blended with (1, 1 - alpha).
  std::vector<std::uint8_t> RGBA;
  std::vector<float> Depth; ///< window depth of the first surface, in [0, 1] (1 where none)
  RayCounters Counters;
};

/// Casts one ray per pixel through the caster with TBB. The camera is given
/// as the 4x4 world -> normalized device coordinates matrix (row-major,
/// OpenGL convention, z in [-1, 1]), so perspective and parallel views and
/// tiles of a larger window all work the same: each pixel's ray runs from
/// its near-plane point to its far-plane point, or to the window depth of
/// what is already drawn there (stopDepth, one per pixel, may be null).
/// Only the rows j with j % rowStride == rowOffset are cast: ranks that
/// share one image (sort-first) each take their rows; the others stay empty.
/// With a domain (sort-last), rays are clipped to that box: a rank casts
/// only through its own part of space and its pixels' depths composite
/// with the other ranks' into the single-rank picture; transparent layers
/// found in the box are blended into one fragment per pixel for
/// TransparentBands to blend with the other ranks'.
class SurfaceImageRenderer
{
public:
  static SurfaceImage Render(const FluidSurfaceRayCaster& caster, const double worldToNdc[16],
    int width, int height, const SurfaceShading& shading, bool cameraInsideFluid = false,
    const float* stopDepth = nullptr, int rowOffset = 0, int rowStride = 1,
    const SpatialPartition::Box* domain = nullptr);
  /// The same into image and bins (the per-tile lists) that the caller keeps
  /// from frame to frame: their buffers are reused. New ones cost a page
  /// fault per 4 KiB, some 10 us on these machines, 16 ms of a 960x540 frame.
  static void Render(const FluidSurfaceRayCaster& caster, const double worldToNdc[16], int width,
    int height, const SurfaceShading& shading, SurfaceImage& image, ScreenTileBins& bins,
    bool cameraInsideFluid = false, const float* stopDepth = nullptr, int rowOffset = 0,
    int rowStride = 1, const SpatialPartition::Box* domain = nullptr);
};

} // namespace raysuite::fluid
