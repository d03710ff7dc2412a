// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <vector>

namespace raysuite::fluid
{

class OccluderGrid;

/// How to shade: a solid colour, or the kernels' attribute through a colour
/// table, lit by a headlight (diffuse + ambient). The defaults of the knobs
/// a user sets (OpacityCutoff, MaxLayers, AmbientOcclusionSamples) are the
/// only ones: vtkFluidSurfaceMapper starts each frame's shading from its
/// copy of this struct.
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

} // namespace raysuite::fluid
