// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "FluidSurfaceRayCaster.h"
#include "RayCounters.h"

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
  std::vector<std::uint8_t> RGBA;  ///< premultiplied-free RGBA8, alpha 0 where no surface
  std::vector<float> Depth;        ///< window depth in [0, 1] (1 where no surface)
  std::vector<float> Intensity;    ///< shading factor where hit, for colour mapping
  std::vector<double> Attribute;   ///< interpolated attribute per pixel (when present)
  int AttributeComponents = 0;
  RayCounters Counters;
};

/// How to shade: a solid colour lit by a headlight (diffuse + ambient).
struct SurfaceShading
{
  std::array<double, 3> Color{ 0.3, 0.55, 0.9 };
  double Ambient = 0.2;
  double Diffuse = 0.8;
  /// Ambient occlusion: cosine-weighted rays over the hemisphere of the
  /// normal, reaching AmbientOcclusionDistance (world units), scale the
  /// shading by the fraction that escapes; 0 samples: no rays at all.
  int AmbientOcclusionSamples = 0;
  double AmbientOcclusionDistance = 1.0;
  /// Directional lights that cast hard shadows (unit vectors towards each
  /// light, and intensities), mixed with the headlight by intensity; empty:
  /// no shadow rays. ShadowStart skips the first stretch of a shadow ray
  /// (inner spheres reaching through thin surfaces), ShadowReach ends it.
  std::vector<std::array<double, 3>> ShadowLights;
  std::vector<double> ShadowLightIntensities;
  double HeadlightIntensity = 1.0;
  double ShadowStart = 0.0;
  double ShadowReach = 1.0;
};

/// Casts one ray per pixel through the caster with TBB. The camera is given
/// as the 4x4 world -> normalized device coordinates matrix (row-major,
/// OpenGL convention, z in [-1, 1]), so perspective and parallel views and
/// tiles of a larger window all work the same: each pixel's ray runs from
/// its near-plane to its far-plane point.
class SurfaceImageRenderer
{
public:
  static SurfaceImage Render(const FluidSurfaceRayCaster& caster, const double worldToNdc[16],
    int width, int height, const SurfaceShading& shading, bool cameraInsideFluid = false);
};

} // namespace raysuite
