// SPDX-License-Identifier: BSD-3-Clause
#include "BlockRayCaster.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace raysuite::tv
{

BlockRayCaster::BlockRayCaster(const ScalarVolume& volume, const TransferFunction& tf, const RayCastOptions& options,
  const std::array<std::int64_t, 3>* wholeCells, const std::vector<std::array<float, 4>>* table)
  : Volume(volume)
  , Tf(tf)
  , Options(options)
{
  if (!(options.SampleDistance > 0) || !std::isfinite(options.SampleDistance))
    throw std::invalid_argument("sample distance must be positive");
  Table = table ? *table : tf.ForStep(options.SampleDistance);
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

namespace
{

/// A ray in the piece's grid coordinates at its first sample, the step
/// between samples, and its direction (for shading).
struct Ray
{
  double Start[3], Step[3];
  float Direction[3];
};

struct MarchResult
{
  std::uint64_t Samples = 0, Nans = 0, Gradients = 0;
};

/// What one march needs, taken out of the caster once per block.
struct MarchConstants
{
  const float* Values;
  std::int64_t Stride[3], Step[3], Cells[3];
  bool Flat[3];
  const float* Table; ///< 4 floats per entry, premultiplied
  float TableLow, TableScale;
  int TableLast;
  float EarlyTermination, SignificantOpacity;
  float InverseSpacing[3];
  float Ambient, Diffuse, Specular, SpecularPower;
};

/// Front to back along one ray through one block: samples kBegin..kEnd-1.
template <bool Shade>
MarchResult March(const MarchConstants& c, const VolumeBlocks::Block& block,
  const Ray& ray, std::int64_t kBegin, std::int64_t kEnd, double dt, float& r, float& g, float& b, float& a,
  float& depth)
{
  MarchResult out;
  // Trilinear in the block's cells: cell index clamped to the block (the
  // samples are in it up to rounding), weights to [0, 1].
  // Cells are at least 0, so truncation is floor once clamped (no floor
  // call per sample).
  double cellLow[3], cellEnd[3];
  std::int64_t cellLast[3];
  for (int d = 0; d < 3; ++d)
  {
    cellLast[d] = std::min(block.Cell1[d], c.Cells[d]) - 1;
    cellLow[d] = double(block.Cell0[d]);
    cellEnd[d] = double(cellLast[d] + 1);
  }
  const std::int64_t s0 = c.Step[0], s1 = c.Step[1], s2 = c.Step[2];
  double q[3] = { ray.Start[0], ray.Start[1], ray.Start[2] };
  for (std::int64_t k = kBegin; k < kEnd && a < c.EarlyTermination; ++k)
  {
    std::int64_t index = 0;
    float l[3];
    for (int d = 0; d < 3; ++d)
    {
      const double at = std::min(std::max(q[d], cellLow[d]), cellEnd[d]);
      const std::int64_t cell = std::min(std::int64_t(at), cellLast[d]);
      l[d] = c.Flat[d] ? 0.f : std::min(float(at - double(cell)), 1.f);
      index += cell * c.Stride[d];
      q[d] += ray.Step[d];
    }
    const float* v = c.Values + index;
    const float v000 = v[0], v100 = v[s0], v010 = v[s1], v110 = v[s1 + s0];
    const float v001 = v[s2], v101 = v[s2 + s0], v011 = v[s2 + s1], v111 = v[s2 + s1 + s0];
    const float f00 = v000 + l[0] * (v100 - v000), f10 = v010 + l[0] * (v110 - v010);
    const float f01 = v001 + l[0] * (v101 - v001), f11 = v011 + l[0] * (v111 - v011);
    const float f0 = f00 + l[1] * (f10 - f00), f1 = f01 + l[1] * (f11 - f01);
    const float value = f0 + l[2] * (f1 - f0);
    ++out.Samples;
    if (std::isnan(value))
    {
      ++out.Nans; // NaN voxels are transparent
      continue;
    }
    const float x = (value - c.TableLow) * c.TableScale;
    const int entry = x <= 0.f ? 0 : (x >= float(c.TableLast) ? c.TableLast : int(x + 0.5f));
    const float* s = c.Table + 4 * entry;
    const float w = 1.f - a;
    if (Shade && s[3] > 0)
    {
      // The trilinear interpolant's gradient from the same corners.
      ++out.Gradients;
      const float d0 = (v100 - v000) + l[1] * ((v110 - v010) - (v100 - v000));
      const float d1 = (v101 - v001) + l[1] * ((v111 - v011) - (v101 - v001));
      const float gx = (d0 + l[2] * (d1 - d0)) * c.InverseSpacing[0];
      const float gy = ((f10 - f00) + l[2] * ((f11 - f01) - (f10 - f00))) * c.InverseSpacing[1];
      const float gz = (f1 - f0) * c.InverseSpacing[2];
      const float norm = std::sqrt(gx * gx + gy * gy + gz * gz);
      // Headlight: light and view along the ray; two-sided.
      const float cosine =
        norm > 0 ? std::abs(gx * ray.Direction[0] + gy * ray.Direction[1] + gz * ray.Direction[2]) / norm : 1.f;
      const float light = c.Ambient + c.Diffuse * cosine;
      const float spec = c.Specular * std::pow(cosine, c.SpecularPower) * s[3];
      r += w * std::min(s[3], s[0] * light + spec), g += w * std::min(s[3], s[1] * light + spec),
        b += w * std::min(s[3], s[2] * light + spec), a += w * s[3];
    }
    else
      r += w * s[0], g += w * s[1], b += w * s[2], a += w * s[3];
    // The first sample that is itself significant: the same sample
    // whichever block renders it.
    if (!(depth < INFINITY) && s[3] >= c.SignificantOpacity)
      depth = float(double(k) * dt);
  }
  return out;
}


} // namespace

void BlockRayCaster::Render(const VolumeCamera& camera, const VolumeCamera::Frame& frame,
  const VolumeBlocks::Block& block, TileImage& tile, VolumeCounters& counters, const std::array<int, 4>* pixels) const
{
  const double dt = Options.SampleDistance, inverseDt = 1.0 / dt;
  std::uint64_t samples = 0, nans = 0, gradients = 0;
  MarchConstants march{};
  march.Values = Volume.Values;
  for (int d = 0; d < 3; ++d)
  {
    march.Stride[d] = Stride[d], march.Step[d] = Step[d], march.Cells[d] = Cells[d], march.Flat[d] = Flat[d];
    march.InverseSpacing[d] = float(InverseSpacing[d]);
  }
  march.Table = Table.front().data();
  march.TableLow = float(Tf.GetLow());
  march.TableScale = float(Tf.GetScale());
  march.TableLast = Tf.GetSize() - 1;
  march.EarlyTermination = Options.EarlyTermination;
  march.SignificantOpacity = Options.SignificantOpacity;
  march.Ambient = Options.Ambient, march.Diffuse = Options.Diffuse, march.Specular = Options.Specular,
  march.SpecularPower = Options.SpecularPower;
  int xBegin = 0, xEnd = tile.Width, yBegin = 0, yEnd = tile.Height;
  if (pixels)
  {
    xBegin = std::max(0, (*pixels)[0] - tile.X0), xEnd = std::min(tile.Width, (*pixels)[1] - tile.X0);
    yBegin = std::max(0, (*pixels)[2] - tile.Y0), yEnd = std::min(tile.Height, (*pixels)[3] - tile.Y0);
  }
  for (int y = yBegin; y < yEnd; ++y)
    for (int x = xBegin; x < xEnd; ++x)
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
        const double inverse = 1.0 / dir[a];
        double a0 = (block.Low[a] - o[a]) * inverse, a1 = (block.High[a] - o[a]) * inverse;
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
      // Samples k * dt in [t0, t1): the same test as k * dt < t1, so every
      // sample belongs to exactly one block.
      // A first guess (truncation: t >= 0), made exact by the loops below;
      // no ceil call per pixel and block.
      std::int64_t kBegin = std::int64_t(t0 * inverseDt), kEnd = std::int64_t(t1 * inverseDt);
      // The first k with k dt >= t0 and the first with k dt >= t1, exactly:
      // the neighbour block's t0 is this one's t1, bit for bit.
      while (double(kBegin - 1) * dt >= t0)
        --kBegin;
      while (double(kBegin) * dt < t0)
        ++kBegin;
      while (double(kEnd - 1) * dt >= t1)
        --kEnd;
      while (double(kEnd) * dt < t1)
        ++kEnd;
      if (kEnd <= kBegin)
        continue;
      Ray ray{ { start[0] + double(kBegin) * dt * step[0], start[1] + double(kBegin) * dt * step[1],
                 start[2] + double(kBegin) * dt * step[2] },
        { dt * step[0], dt * step[1], dt * step[2] }, { float(dir[0]), float(dir[1]), float(dir[2]) } };
      const MarchResult m = Options.Shading
        ? March<true>(march, block, ray, kBegin, kEnd, dt, r, g, bl, al, depth)
        : March<false>(march, block, ray, kBegin, kEnd, dt, r, g, bl, al, depth);
      samples += m.Samples, nans += m.Nans, gradients += m.Gradients;
      tile.Rgba[4 * p] = r, tile.Rgba[4 * p + 1] = g, tile.Rgba[4 * p + 2] = bl, tile.Rgba[4 * p + 3] = al;
      tile.Depth[p] = depth;
    }
  counters.Samples += samples;
  counters.NanSamples += nans;
  counters.GradientEvaluations += gradients;
}

} // namespace raysuite::tv
