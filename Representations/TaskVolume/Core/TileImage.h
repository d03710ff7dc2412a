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

  /// this = this over behind (this is in front).
  void Over(const TileImage& behind)
  {
    const std::size_t n = Depth.size();
    for (std::size_t p = 0; p < n; ++p)
    {
      const float t = 1.f - Rgba[4 * p + 3];
      for (int c = 0; c < 4; ++c)
        Rgba[4 * p + c] += t * behind.Rgba[4 * p + c];
      if (!(Depth[p] < std::numeric_limits<float>::infinity()))
        Depth[p] = behind.Depth[p];
    }
  }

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
                Samples = 0, NanSamples = 0, GradientEvaluations = 0, CompositeSteps = 0;
};

} // namespace raysuite::tv
