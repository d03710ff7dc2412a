// SPDX-License-Identifier: BSD-3-Clause
// Fields, transfer functions and cameras shared by the TaskVolume tests.
#pragma once

#include "TaskVolumeRenderer.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace raysuite::tv::fixtures
{

struct Field
{
  ScalarVolume Volume;
  std::vector<float> Values;

  Field(std::int64_t nx, std::int64_t ny, std::int64_t nz,
    std::array<double, 3> spacing = { 0.7, 1.1, 0.9 }, std::array<double, 3> origin = { -3, 2, 5 })
  {
    Volume.Dims = { nx, ny, nz };
    Volume.Spacing = spacing;
    Volume.Origin = origin;
    Values.resize(std::size_t(nx * ny * nz));
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> noise(-0.05f, 0.05f);
    for (std::int64_t k = 0; k < nz; ++k)
      for (std::int64_t j = 0; j < ny; ++j)
        for (std::int64_t i = 0; i < nx; ++i)
        {
          const double x = double(i) / double(std::max<std::int64_t>(1, nx - 1)) - 0.5,
                       y = double(j) / double(std::max<std::int64_t>(1, ny - 1)) - 0.5,
                       z = double(k) / double(std::max<std::int64_t>(1, nz - 1)) - 0.5;
          Values[std::size_t(i + nx * (j + ny * k))] =
            float(std::exp(-(x * x + y * y + z * z) * 8) +
              0.5 * std::exp(-((x - 0.3) * (x - 0.3)) * 40)) +
            noise(rng);
        }
    Volume.Values = Values.data();
  }
  std::array<double, 3> Center() const
  {
    std::array<double, 3> c{};
    for (int a = 0; a < 3; ++a)
      c[a] = Volume.Origin[a] + 0.5 * Volume.Spacing[a] * double(Volume.Dims[a] - 1);
    return c;
  }
};

inline TransferFunction Ramp(float opacity)
{
  std::vector<std::array<float, 4>> t(256);
  for (int i = 0; i < 256; ++i)
  {
    const float s = float(i) / 255.f;
    t[std::size_t(i)] = { s, 1 - s, 0.5f, s < 0.3f ? 0.f : opacity * (s - 0.3f) / 0.7f };
  }
  return TransferFunction(t, 0.0, 1.2, 1.0);
}

inline PixelCamera Looking(
  const Field& f, const std::array<double, 3>& from, bool parallel, int w = 40, int h = 30)
{
  PixelCamera c;
  const auto center = f.Center();
  for (int a = 0; a < 3; ++a)
  {
    c.FocalPoint[a] = center[a];
    c.Position[a] = center[a] + from[a];
  }
  c.ViewUp[0] = 0, c.ViewUp[1] = 0, c.ViewUp[2] = 1;
  c.ViewAngle = 40;
  c.Parallel = parallel;
  c.ParallelScale = 18;
  c.Width = w;
  c.Height = h;
  return c;
}

inline double MaxDifference(const VolumeImage& a, const VolumeImage& b)
{
  double m = 0;
  for (std::size_t i = 0; i < a.Rgba.size(); ++i)
    m = std::max(m, double(std::abs(a.Rgba[i] - b.Rgba[i])));
  return m;
}

/// One rank's piece of a field: global vertices [Low, High] per axis (VTK
/// extents: neighbouring pieces share their border vertices).
struct FieldPiece
{
  ScalarVolume Volume;
  std::vector<float> Values;

  FieldPiece(
    const Field& f, const std::array<std::int64_t, 3>& low, const std::array<std::int64_t, 3>& high)
  {
    Volume = f.Volume;
    for (int a = 0; a < 3; ++a)
    {
      Volume.Offset[a] = low[a];
      Volume.Dims[a] = high[a] >= low[a] ? high[a] - low[a] + 1 : 0;
    }
    const auto& d = f.Volume.Dims;
    Values.reserve(std::size_t(Volume.Dims[0] * Volume.Dims[1] * Volume.Dims[2]));
    for (std::int64_t k = low[2]; k <= high[2]; ++k)
      for (std::int64_t j = low[1]; j <= high[1]; ++j)
        for (std::int64_t i = low[0]; i <= high[0]; ++i)
          Values.push_back(f.Values[std::size_t(i + d[0] * (j + d[1] * k))]);
    Volume.Values = Values.empty() ? nullptr : Values.data();
  }
};

} // namespace raysuite::tv::fixtures
