// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

namespace raysuite::tv
{

/// A rectangle of the image: premultiplied RGBA in floats and the depth of
/// the first significant sample, per pixel. A block's image covers only the
/// part of its tile the block can reach (its footprint); outside, the tile
/// is transparent. Front-to-back "over" of two such images is associative,
/// so tiles composite in any tree order; the front one grows to cover both.
struct TileImage
{
  int X0 = 0, Y0 = 0, Width = 0, Height = 0; ///< in image pixels
  std::vector<float> Rgba;                   ///< 4 per pixel, premultiplied
  std::vector<float> Depth;                  ///< ray distance, +inf where nothing significant

  void Reset(int x0, int y0, int w, int h)
  {
    X0 = x0, Y0 = y0, Width = std::max(0, w), Height = std::max(0, h);
    Rgba.assign(std::size_t(4) * std::size_t(Width) * std::size_t(Height), 0.f);
    Depth.assign(std::size_t(Width) * std::size_t(Height), std::numeric_limits<float>::infinity());
  }

  /// Reset() without clearing: for a writer that sets every pixel (a block
  /// cast into a tile image of its own), so the frame pays no memset per task.
  void Allocate(int x0, int y0, int w, int h)
  {
    X0 = x0, Y0 = y0, Width = std::max(0, w), Height = std::max(0, h);
    Rgba.resize(std::size_t(4) * std::size_t(Width) * std::size_t(Height));
    Depth.resize(std::size_t(Width) * std::size_t(Height));
  }

  /// Room for pixels without reallocating (an image taken from a pool for
  /// any part of any tile: a reallocation would fault in new pages).
  void Reserve(std::size_t pixels)
  {
    Rgba.reserve(4 * pixels);
    Depth.reserve(pixels);
  }

  /// this = this over behind (this is in front). AVX2 where the CPU has
  /// it (chosen at run time), else the scalar loop; both give the same.
  void Over(const TileImage& behind);

  /// The blend itself, for n pixels (also used by the tests).
  static void OverPixels(
    float* rgba, float* depth, const float* behindRgba, const float* behindDepth, std::size_t n);
  static void OverPixelsScalar(float* rgba, float* depth, const float* behindRgba,
    const float* behindDepth, std::size_t begin, std::size_t end);
  static bool HasAvx2();

  /// Whether every pixel of the rectangle (x0, y0, w, h) reached threshold.
  bool Saturated(float threshold, int x0, int y0, int w, int h) const
  {
    if (x0 < X0 || y0 < Y0 || x0 + w > X0 + Width || y0 + h > Y0 + Height)
      return false; // part of it is transparent
    for (int y = y0; y < y0 + h; ++y)
      for (int x = x0; x < x0 + w; ++x)
        if (Rgba[4 * (std::size_t(y - Y0) * std::size_t(Width) + std::size_t(x - X0)) + 3] <
          threshold)
          return false;
    return true;
  }

private:
  /// Cover (x0, y0, w, h) too; the new pixels transparent.
  void Grow(int x0, int y0, int w, int h);
};

/// What a frame did, so tests can prove work is skipped.
struct VolumeCounters
{
  std::uint64_t BlocksVisible = 0, BlocksSkippedEmpty = 0, RenderTasks = 0,
                RenderTasksCancelled = 0, Samples = 0, NanSamples = 0, GradientEvaluations = 0,
                CompositeSteps = 0, BytesSent = 0, BlocksLoaded = 0,
                BytesRead = 0, ///< offline: bricks read this frame
    HelperTasks = 0;           ///< render tasks run by the ranks' idle-core helpers
};

} // namespace raysuite::tv
