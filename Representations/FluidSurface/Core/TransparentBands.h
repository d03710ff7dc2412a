// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "SurfaceImageRenderer.h"

#include <array>
#include <cstddef>
#include <vector>

namespace raysuite::fluid
{

/// Sort-last compositing of transparent Fluid Surface images by direct
/// send. Each rank casts only through its own box and blends the layers it
/// finds there into one premultiplied fragment per pixel. The boxes are
/// disjoint and convex, so along a ray each box's layers lie in one interval
/// of t and the intervals do not interleave: ordering a pixel's fragments
/// by the depth of their first layer is their visibility order, and
/// blending them front to back gives the single-rank picture (up to one
/// 8-bit rounding per box, and MaxLayers / OpacityCutoff applied per box).
/// The image is cut into one band of rows per rank; every rank sends each
/// band's covered pixels to the band's rank, which blends them.
class TransparentBands
{
public:
  /// Rows [first, second) of band b of `bands` over `height` rows.
  static std::array<int, 2> Rows(int height, int bands, int b);
  /// The covered pixels (alpha > 0) of image cut into one buffer per band,
  /// two doubles per pixel (its index and depth, its colour; bit patterns,
  /// not numbers). The buffer of band `keep` stays empty: Blend() reads
  /// that band from the image itself.
  static std::vector<std::vector<double>> Split(const SurfaceImage& image, int bands, int keep);
  /// Blends this rank's own pixels of band `band` with `count` fragments
  /// received from the others (as Split() packs them, any order), front to
  /// back by depth, into the band's rows; all other rows are cleared (no
  /// fluid, depth 1), since their bands' ranks draw them.
  static void Blend(
    SurfaceImage& image, int bands, int band, const double* fragments, std::size_t count);
  /// Doubles per fragment in Split()'s buffers.
  static constexpr std::size_t FragmentSize = 2;
};

} // namespace raysuite::fluid
