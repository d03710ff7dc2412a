// SPDX-License-Identifier: BSD-3-Clause
#pragma once

namespace raysuite::fluid
{

/// Accuracy knobs of the surface intersection (thesis 3.4.3), read by the
/// queries of FluidSurfaceRayCaster only (a change needs no rebuild). The
/// defaults here are the only ones: vtkFluidSurfaceMapper keeps this struct,
/// and the representation's XML defaults are tested against it
/// (FluidSurfaceKnobs.XmlDefaultsAreTheCoresDefaults). Lengths in h_avg.
struct SurfaceSettings
{
  double SurfaceThreshold = 0.2; ///< iso value of phi
  double SamplingStep = 0.1;     ///< sampling step in h_avg
  int BisectionSteps = 6;        ///< value-weighted bisection iterations
  bool OffsetCulling = true;     ///< first pass near the frontmost kernel
  double CullingOffset = 0.5;    ///< its offset in h_avg
  /// The full traversal gathers the ray in segments of this many h_avg
  /// (0: the whole ray at once, as the thesis' listing 3.2).
  double TraversalSegment = 4.0;
  /// Primary rays of an image walk per-tile front-to-back lists of this
  /// many pixels square for the culled first pass instead of traversing
  /// Embree's BVH (the same candidates, found faster); 0: Embree for all.
  int ScreenTileSize = 8;
};

} // namespace raysuite::fluid
