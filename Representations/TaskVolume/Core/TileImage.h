// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

namespace raysuite::tv
{

/// A rectangle of the image: premultiplied RGBA in floats and the depth of
/// the first significant sample, per pixel. Front-to-back "over" of two
/// such images is associative, so tiles composite in any tree order.
struct TileImage
{
  int X0 = 0, Y0 = 0, Width = 0, Height = 0;
  std::vector<float> Rgba;  ///< 4 per pixel, premultiplied
  std::vector<float> Depth; ///< ray distance, +inf where nothing significant

  void Reset(int x0, int y0, int w, int h)
  {
    X0 = x0, Y0 = y0, Width = w, Height = h;
    Rgba.assign(std::size_t(4) * std::size_t(w) * std::size_t(h), 0.f);
    Depth.assign(std::size_t(w) * std::size_t(h), std::numeric_limits<float>::infinity());
  }

  /// this = this over behind (this is in front). AVX2 where the CPU has
  /// it (chosen at run time), else the scalar loop; both give the same.
  void Over(const TileImage& behind) { OverPixels(Rgba.data(), Depth.data(), behind.Rgba.data(), behind.Depth.data(), Depth.size()); }

  /// The blend itself, for n pixels (also used by the tests).
  static void OverPixels(float* rgba, float* depth, const float* behindRgba, const float* behindDepth, std::size_t n);
  static void OverPixelsScalar(float* rgba, float* depth, const float* behindRgba, const float* behindDepth,
    std::size_t begin, std::size_t end);
  static bool HasAvx2();

  /// Whether every pixel's opacity reached threshold.
  bool Saturated(float threshold) const
  {
    for (std::size_t p = 0; p < Depth.size(); ++p)
      if (Rgba[4 * p + 3] < threshold)
        return false;
    return true;
  }
};

/// What a frame did, so tests can prove work is skipped.
struct VolumeCounters
{
  std::uint64_t BlocksVisible = 0, BlocksSkippedEmpty = 0, RenderTasks = 0, RenderTasksCancelled = 0,
                Samples = 0, NanSamples = 0, GradientEvaluations = 0, CompositeSteps = 0, BytesSent = 0;
};

} // namespace raysuite::tv
