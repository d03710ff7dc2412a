// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <vector>

namespace raysuite::tv
{

/// What already lies in front of a block, per pixel of an image rectangle:
/// the accumulated opacity of the blocks before it in visibility order (or
/// a lower bound of it, such as that of a complete front part of a tile).
/// A ray behind opacity a0 stops once its own opacity reaches
/// 1 - (1 - t) / (1 - a0): there the whole ray reaches the early-termination
/// opacity t, as a single front-to-back ray would stop. Pixel culling, the
/// per-pixel form of the tile's opacity culling.
struct FrontOpacity
{
  int X0 = 0, Y0 = 0, Width = 0, Height = 0; ///< in image pixels
  std::size_t End = 0;                       ///< visibility positions [0, End) are in it
  std::vector<float> Alpha;                  ///< per pixel, row by row

  /// The opacity at which a ray of image pixel (x, y) may stop, for an
  /// early-termination opacity t; 0 or less: the pixel is hidden already.
  float StopOpacity(int x, int y, float t) const
  {
    if (x < X0 || y < Y0 || x >= X0 + Width || y >= Y0 + Height)
      return t; // transparent in front
    const float a0 = Alpha[std::size_t(y - Y0) * std::size_t(Width) + std::size_t(x - X0)];
    return a0 < t ? 1.f - (1.f - t) / (1.f - a0) : 0.f;
  }
};

} // namespace raysuite::tv
