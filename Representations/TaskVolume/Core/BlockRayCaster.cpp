// SPDX-License-Identifier: BSD-3-Clause
#include "BlockRayCaster.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace raysuite::tv
{

BlockRayCaster::BlockRayCaster(const ScalarVolume& volume, const TransferFunction& tf, const RayCastOptions& options,
  const std::array<std::int64_t, 3>* wholeCells)
  : Volume(volume)
  , Tf(tf)
  , Options(options)
{
  if (!(options.SampleDistance > 0) || !std::isfinite(options.SampleDistance))
    throw std::invalid_argument("sample distance must be positive");
  Table = tf.ForStep(options.SampleDistance);
  for (int a = 0; a < 3; ++a)
  {
    InverseSpacing[a] = 1.0 / volume.Spacing[a];
    Flat[a] = volume.Dims[a] < 2;
    Stride[a] = a == 0 ? 1 : (a == 1 ? volume.Dims[0] : volume.Dims[0] * volume.Dims[1]);
    Step[a] = Flat[a] ? 0 : Stride[a];
    Cells[a] = std::max<std::int64_t>(1, volume.Dims[a] - 1);
    WholeCells[a] = wholeCells ? (*wholeCells)[a] : volume.Offset[a] + Cells[a];
  }
}

void BlockRayCaster::Render(const VolumeCamera& camera, const VolumeCamera::Frame& frame,
  const VolumeBlocks::Block& block, TileImage& tile, VolumeCounters& counters) const
{
  const double dt = Options.SampleDistance;
  std::uint64_t samples = 0, nans = 0, gradients = 0;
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
          const bool last = Volume.Offset[a] + block.Cell1[a] >= WholeCells[a];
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
      float r = tile.Rgba[4 * p], g = tile.Rgba[4 * p + 1], bl = tile.Rgba[4 * p + 2], al = tile.Rgba[4 * p + 3];
      float depth = tile.Depth[p];
      // The ray in the piece's grid coordinates: grid(t) = start + t * step.
      double start[3], step[3];
      for (int a = 0; a < 3; ++a)
      {
        start[a] = (o[a] - Volume.Origin[a]) * InverseSpacing[a] - double(Volume.Offset[a]);
        step[a] = dir[a] * InverseSpacing[a];
      }
      for (double k = std::ceil(t0 / dt); k * dt < t1 && al < Options.EarlyTermination; k += 1)
      {
        const double t = k * dt;
        // Trilinear at the sample, in the block's cells.
        std::int64_t index = 0;
        float l[3];
        for (int a = 0; a < 3; ++a)
        {
          const double q = start[a] + t * step[a];
          const std::int64_t c = std::clamp(std::int64_t(q), block.Cell0[a], std::min(block.Cell1[a], Cells[a]) - 1);
          l[a] = Flat[a] ? 0.f : std::clamp(float(q - double(c)), 0.f, 1.f);
          index += c * Stride[a];
        }
        const float* v = Volume.Values + index;
        const float f00 = v[0] + l[0] * (v[Step[0]] - v[0]);
        const float f10 = v[Step[1]] + l[0] * (v[Step[1] + Step[0]] - v[Step[1]]);
        const float f01 = v[Step[2]] + l[0] * (v[Step[2] + Step[0]] - v[Step[2]]);
        const float f11 = v[Step[2] + Step[1]] + l[0] * (v[Step[2] + Step[1] + Step[0]] - v[Step[2] + Step[1]]);
        const float f0 = f00 + l[1] * (f10 - f00), f1 = f01 + l[1] * (f11 - f01);
        const float value = f0 + l[2] * (f1 - f0);
        ++samples;
        if (std::isnan(value))
        {
          ++nans; // NaN voxels are transparent
          continue;
        }
        const auto& s = Table[std::size_t(Tf.Index(value))];
        const float w = 1.f - al;
        if (Options.Shading && s[3] > 0)
        {
          // The trilinear interpolant's gradient from the same corners.
          ++gradients;
          const float d0 = (v[Step[0]] - v[0]) + l[1] * ((v[Step[1] + Step[0]] - v[Step[1]]) - (v[Step[0]] - v[0]));
          const float d1 = (v[Step[2] + Step[0]] - v[Step[2]]) +
            l[1] * ((v[Step[2] + Step[1] + Step[0]] - v[Step[2] + Step[1]]) - (v[Step[2] + Step[0]] - v[Step[2]]));
          const float gx = (d0 + l[2] * (d1 - d0)) * float(InverseSpacing[0]);
          const float gy = ((f10 - f00) + l[2] * ((f11 - f01) - (f10 - f00))) * float(InverseSpacing[1]);
          const float gz = (f1 - f0) * float(InverseSpacing[2]);
          const float norm = std::sqrt(gx * gx + gy * gy + gz * gz);
          // Headlight: light and view along the ray; two-sided.
          const float c = norm > 0 ? std::abs(gx * float(dir[0]) + gy * float(dir[1]) + gz * float(dir[2])) / norm : 1.f;
          const float light = Options.Ambient + Options.Diffuse * c;
          const float spec = Options.Specular * std::pow(c, Options.SpecularPower) * s[3];
          r += w * std::min(s[3], s[0] * light + spec), g += w * std::min(s[3], s[1] * light + spec),
            bl += w * std::min(s[3], s[2] * light + spec), al += w * s[3];
        }
        else
          r += w * s[0], g += w * s[1], bl += w * s[2], al += w * s[3];
        // The first sample that is itself significant: the same sample
        // whichever block renders it.
        if (!(depth < INFINITY) && s[3] >= Options.SignificantOpacity)
          depth = float(t);
      }
      tile.Rgba[4 * p] = r, tile.Rgba[4 * p + 1] = g, tile.Rgba[4 * p + 2] = bl, tile.Rgba[4 * p + 3] = al;
      tile.Depth[p] = depth;
    }
  counters.Samples += samples;
  counters.NanSamples += nans;
  counters.GradientEvaluations += gradients;
}

} // namespace raysuite::tv
