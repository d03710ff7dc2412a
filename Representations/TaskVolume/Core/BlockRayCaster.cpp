// SPDX-License-Identifier: BSD-3-Clause
#include "BlockRayCaster.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace raysuite::tv
{

BlockRayCaster::BlockRayCaster(const ScalarVolume& volume, const TransferFunction& tf, const RayCastOptions& options)
  : Volume(volume)
  , Tf(tf)
  , Options(options)
{
  if (!(options.SampleDistance > 0) || !std::isfinite(options.SampleDistance))
    throw std::invalid_argument("sample distance must be positive");
  Table = tf.ForStep(options.SampleDistance);
}

void BlockRayCaster::Render(const VolumeCamera& camera, const VolumeCamera::Frame& frame,
  const VolumeBlocks::Block& block, TileImage& tile, VolumeCounters& counters) const
{
  const auto& d = Volume.Dims;
  const double dt = Options.SampleDistance;
  std::uint64_t samples = 0, nans = 0;
  for (int y = 0; y < tile.Height; ++y)
    for (int x = 0; x < tile.Width; ++x)
    {
      double o[3], dir[3];
      camera.Ray(frame, tile.X0 + x, tile.Y0 + y, o, dir);
      // Half-open interval of the ray inside the block's box.
      double t0 = 0, t1 = INFINITY;
      bool miss = false;
      for (int a = 0; a < 3 && !miss; ++a)
      {
        if (dir[a] == 0)
        {
          // Half-open along the axis too; the last block owns the far face.
          const bool last = block.Cell1[a] >= std::max<std::int64_t>(1, d[a] - 1);
          miss = o[a] < block.Low[a] || o[a] > block.High[a] || (o[a] == block.High[a] && !last);
          continue;
        }
        double a0 = (block.Low[a] - o[a]) / dir[a], a1 = (block.High[a] - o[a]) / dir[a];
        if (a0 > a1)
          std::swap(a0, a1);
        t0 = std::max(t0, a0);
        t1 = std::min(t1, a1);
      }
      if (miss || !(t1 > t0))
        continue;
      const std::size_t p = std::size_t(y) * std::size_t(tile.Width) + std::size_t(x);
      float* rgba = &tile.Rgba[4 * p];
      float& depth = tile.Depth[p];
      for (double k = std::ceil(t0 / dt); k * dt < t1; k += 1)
      {
        if (rgba[3] >= Options.EarlyTermination)
          break;
        const double t = k * dt;
        // Trilinear at the sample, in the block's cells.
        double l[3];
        std::int64_t c[3];
        for (int a = 0; a < 3; ++a)
        {
          const double g = (o[a] + t * dir[a] - Volume.Origin[a]) / Volume.Spacing[a];
          const std::int64_t cells = std::max<std::int64_t>(1, d[a] - 1);
          c[a] = std::clamp(std::int64_t(std::floor(g)), block.Cell0[a], std::min(block.Cell1[a], cells) - 1);
          l[a] = d[a] > 1 ? std::clamp(g - double(c[a]), 0.0, 1.0) : 0.0;
        }
        const std::int64_t sx = d[0] > 1 ? 1 : 0, sy = d[1] > 1 ? d[0] : 0, sz = d[2] > 1 ? d[0] * d[1] : 0;
        const float* v = Volume.Values + c[0] + d[0] * (c[1] + d[1] * c[2]);
        const double f00 = v[0] + l[0] * (v[sx] - v[0]), f10 = v[sy] + l[0] * (v[sy + sx] - v[sy]);
        const double f01 = v[sz] + l[0] * (v[sz + sx] - v[sz]),
                     f11 = v[sz + sy] + l[0] * (v[sz + sy + sx] - v[sz + sy]);
        const double value = (f00 + l[1] * (f10 - f00)) + l[2] * ((f01 + l[1] * (f11 - f01)) - (f00 + l[1] * (f10 - f00)));
        ++samples;
        if (std::isnan(value))
        {
          ++nans; // NaN voxels are transparent
          continue;
        }
        const auto& s = Table[std::size_t(Tf.Index(value))];
        const float w = 1.f - rgba[3];
        for (int ch = 0; ch < 4; ++ch)
          rgba[ch] += w * s[ch];
        // The first sample that is itself significant: the same sample
        // whichever block renders it.
        if (!(depth < INFINITY) && s[3] >= Options.SignificantOpacity)
          depth = float(t);
      }
    }
  counters.Samples += samples;
  counters.NanSamples += nans;
}

} // namespace raysuite::tv
