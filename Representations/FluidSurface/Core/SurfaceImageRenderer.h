// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "FluidSurfaceRayCaster.h"
#include "OccluderGrid.h"
#include "RayCounters.h"
#include "ScreenTileBins.h"
#include "SpatialPartition.h"

#include <array>
#include <cstdint>
#include <vector>

namespace raysuite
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

/// How to shade: a solid colour, or the kernels' attribute through a colour
/// table, lit by a headlight (diffuse + ambient).
struct SurfaceShading
{
  std::array<double, 3> Color{ 0.3, 0.55, 0.9 };
  /// Colour mapping of the interpolated attribute (when the caster has one):
  /// ColorTable holds RGB triples sampled evenly over ColorRange (over its
  /// log10 with ColorLogScale); ColorComponent -1 maps the magnitude.
  std::vector<float> ColorTable;
  std::array<double, 2> ColorRange{ 0.0, 1.0 };
  int ColorComponent = -1;
  bool ColorLogScale = false;
  std::array<float, 3> NanColor{ 1.0f, 0.0f, 0.0f };
  /// Opacity of each surface layer: below 1, continuation rays go on behind
  /// every crossing of the surface (entries and exits, thesis 3.4.3) and the
  /// layers are blended front to back until OpacityCutoff or MaxLayers.
  double Opacity = 1.0;
  double OpacityCutoff = 0.99;
  int MaxLayers = 16;
  double Ambient = 0.2;
  double Diffuse = 0.8;
  /// Ambient occlusion: cosine-weighted rays over the hemisphere of the
  /// normal, reaching AmbientOcclusionDistance (world units), scale the
  /// shading by the fraction that escapes; 0 samples: no rays at all.
  int AmbientOcclusionSamples = 0;
  double AmbientOcclusionDistance = 1.0;
  /// Directional lights that cast hard shadows (unit vectors towards each
  /// light, and intensities), added to the headlight's by intensity; none
  /// (and no point lights): no shadow rays. ShadowStart skips the first stretch of a shadow ray
  /// (inner spheres reaching through thin surfaces), ShadowReach ends it.
  std::vector<std::array<double, 3>> ShadowLights;
  std::vector<double> ShadowLightIntensities;
  /// Positional lights that cast hard shadows: positions, intensities and,
  /// for spot lights, the unit axis and the cosine of the cone half angle
  /// (-1: a point light). Their shadow rays end at the light.
  std::vector<std::array<double, 3>> PointLights;
  std::vector<double> PointLightIntensities;
  std::vector<std::array<double, 3>> PointLightAxes;
  std::vector<double> PointLightConeCosines;
  double HeadlightIntensity = 1.0;
  double ShadowStart = 0.0;
  double ShadowReach = 1.0;
  /// Sort-last: the other ranks' fluid, coarsely, for shadow rays that leave
  /// this rank's kernels (null: they see the caster's kernels only).
  const OccluderGrid* ShadowOccluders = nullptr;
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
  static void Render(const FluidSurfaceRayCaster& caster, const double worldToNdc[16], int width, int height,
    const SurfaceShading& shading, SurfaceImage& image, ScreenTileBins& bins, bool cameraInsideFluid = false,
    const float* stopDepth = nullptr, int rowOffset = 0, int rowStride = 1,
    const SpatialPartition::Box* domain = nullptr);
};

} // namespace raysuite
