// SPDX-License-Identifier: BSD-3-Clause
// A deliberately plain reference of Task Volume's pictures, written from the
// equations and sharing nothing with BlockRayCaster or TaskVolumeRenderer
// (see TestTaskVolumeOracle.cpp); used on one rank and over MPI ranks.
#pragma once

#include "TaskVolumeFixtures.h"
#include "TaskVolumeRenderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace raysuite::tv::plain
{

// ---------------------------------------------------------------------------
// The plain reference: its own types, nothing from raysuite::tv.
// ---------------------------------------------------------------------------

struct PlainGrid
{
  long N[3];
  double Origin[3], Spacing[3];
  std::vector<float> Values; // x fastest

  double At(long i, long j, long k) const { return Values[std::size_t(i + N[0] * (j + N[1] * k))]; }
};

struct PlainTf
{
  std::vector<std::array<float, 4>> Rgba; // straight colour, opacity per unit length
  double Low, High, Unit;
};

struct PlainCamera
{
  double Eye[3], Focus[3], Up[3];
  double AngleDegrees;
  bool Parallel;
  double ParallelScale;
  int W, H;
};

struct PlainShading
{
  bool On = false;
  double Ka = 0.3, Kd = 0.7, Ks = 0.2, Power = 20;
};

struct PlainImage
{
  int W = 0, H = 0;
  std::vector<double> Rgba; // premultiplied, pixel (x, y) at 4 * (y * W + x)
};

inline double Dot(const double* a, const double* b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

inline void Cross(const double* a, const double* b, double* c)
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

inline void Normalize(double* a)
{
  const double n = std::sqrt(Dot(a, a));
  for (int i = 0; i < 3; ++i)
    a[i] /= n;
}

/// Trilinear value at grid coordinates g (in vertex units), and its
/// gradient in world units: within a cell the interpolant is linear along
/// each axis, so the partial derivative along x is the difference of the
/// interpolant at the cell's two x faces (same y, z weights), divided by
/// the spacing.
inline double Trilinear(const PlainGrid& grid, const double g[3], double gradient[3])
{
  long c[3];
  double w[3];
  for (int a = 0; a < 3; ++a)
  {
    c[a] = std::clamp(long(std::floor(g[a])), 0L, std::max(0L, grid.N[a] - 2));
    w[a] = grid.N[a] > 1 ? std::clamp(g[a] - double(c[a]), 0.0, 1.0) : 0.0;
  }
  auto corner = [&](int di, int dj, int dk)
  {
    return grid.At(std::min(c[0] + di, grid.N[0] - 1), std::min(c[1] + dj, grid.N[1] - 1),
      std::min(c[2] + dk, grid.N[2] - 1));
  };
  auto value = [&](double wx, double wy, double wz)
  {
    double v = 0;
    for (int dk = 0; dk < 2; ++dk)
      for (int dj = 0; dj < 2; ++dj)
        for (int di = 0; di < 2; ++di)
          v += (di ? wx : 1 - wx) * (dj ? wy : 1 - wy) * (dk ? wz : 1 - wz) * corner(di, dj, dk);
    return v;
  };
  gradient[0] = (value(1, w[1], w[2]) - value(0, w[1], w[2])) / grid.Spacing[0];
  gradient[1] = (value(w[0], 1, w[2]) - value(w[0], 0, w[2])) / grid.Spacing[1];
  gradient[2] = (value(w[0], w[1], 1) - value(w[0], w[1], 0)) / grid.Spacing[2];
  return value(w[0], w[1], w[2]);
}

/// Rows [y0, y1) of the picture into image (sized W x H by the caller), so
/// that a caller may split the rows over threads.
inline void PlainRayCastRows(const PlainGrid& grid, const PlainTf& tf, const PlainCamera& cam,
  double dt, const PlainShading& shading, int y0, int y1, PlainImage& image)
{
  double forward[3], right[3], up[3];
  for (int a = 0; a < 3; ++a)
    forward[a] = cam.Focus[a] - cam.Eye[a];
  Normalize(forward);
  Cross(forward, cam.Up, right);
  Normalize(right);
  Cross(right, forward, up);
  const double half = cam.Parallel ? cam.ParallelScale : std::tan(cam.AngleDegrees * M_PI / 360.0);
  const double aspect = double(cam.W) / double(cam.H);
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a)
    lo[a] = grid.Origin[a], hi[a] = grid.Origin[a] + grid.Spacing[a] * double(grid.N[a] - 1);
  const int entries = int(tf.Rgba.size());
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < cam.W; ++x)
    {
      // Normalised device coordinates of the pixel centre, in [-1, 1].
      const double sx = (2.0 * (x + 0.5) / cam.W - 1) * half * aspect;
      const double sy = (2.0 * (y + 0.5) / cam.H - 1) * half;
      double o[3], d[3];
      for (int a = 0; a < 3; ++a)
      {
        o[a] = cam.Parallel ? cam.Eye[a] + sx * right[a] + sy * up[a] : cam.Eye[a];
        d[a] = cam.Parallel ? forward[a] : forward[a] + sx * right[a] + sy * up[a];
      }
      Normalize(d);
      // The ray's interval in the box (t >= 0).
      double t0 = 0, t1 = INFINITY;
      bool miss = false;
      for (int a = 0; a < 3; ++a)
      {
        if (d[a] == 0)
        {
          miss = miss || o[a] < lo[a] || o[a] > hi[a];
          continue;
        }
        double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
        if (ta > tb)
          std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
      }
      if (miss || !(t1 > t0))
        continue;
      double C[3] = { 0, 0, 0 }, A = 0;
      for (long k = long(std::ceil(t0 / dt)); double(k) * dt < t1; ++k)
      {
        const double t = double(k) * dt;
        if (t < t0)
          continue;
        double g[3], gradient[3];
        for (int a = 0; a < 3; ++a)
          g[a] = (o[a] + t * d[a] - grid.Origin[a]) / grid.Spacing[a];
        const double v = Trilinear(grid, g, gradient);
        const double u = (v - tf.Low) / (tf.High - tf.Low) * double(entries - 1);
        const int e = u <= 0 ? 0 : (u >= entries - 1 ? entries - 1 : int(std::floor(u + 0.5)));
        const auto& s = tf.Rgba[std::size_t(e)];
        const double alpha = 1 - std::pow(1 - std::clamp(double(s[3]), 0.0, 1.0), dt / tf.Unit);
        double c[3] = { s[0] * alpha, s[1] * alpha, s[2] * alpha };
        if (shading.On && alpha > 0)
        {
          const double n = std::sqrt(Dot(gradient, gradient));
          const double cosine = n > 0 ? std::abs(Dot(gradient, d)) / n : 1.0;
          const double light = shading.Ka + shading.Kd * cosine;
          const double spec = shading.Ks * std::pow(cosine, shading.Power) * alpha;
          for (double& ci : c)
            ci = std::min(alpha, ci * light + spec);
        }
        for (int i = 0; i < 3; ++i)
          C[i] += (1 - A) * c[i];
        A += (1 - A) * alpha;
      }
      double* out = &image.Rgba[std::size_t(4 * (y * cam.W + x))];
      out[0] = C[0], out[1] = C[1], out[2] = C[2], out[3] = A;
    }
}

inline PlainImage PlainRayCast(const PlainGrid& grid, const PlainTf& tf, const PlainCamera& cam,
  double dt, const PlainShading& shading = {})
{
  PlainImage image;
  image.W = cam.W, image.H = cam.H;
  image.Rgba.assign(std::size_t(4 * cam.W * cam.H), 0.0);
  PlainRayCastRows(grid, tf, cam, dt, shading, 0, cam.H, image);
  return image;
}

// ---------------------------------------------------------------------------
// Test scaffolding: the same scene handed to both.
// ---------------------------------------------------------------------------

using fixtures::Field;

inline PlainGrid ToPlain(const Field& f)
{
  PlainGrid g;
  for (int a = 0; a < 3; ++a)
    g.N[a] = long(f.Volume.Dims[a]), g.Origin[a] = f.Volume.Origin[a],
    g.Spacing[a] = f.Volume.Spacing[a];
  g.Values = f.Values;
  return g;
}

/// The transfer function of both, from one straight-colour table.
inline std::vector<std::array<float, 4>> RampTable(float opacity, float brightness = 1.f)
{
  std::vector<std::array<float, 4>> t(256);
  for (int i = 0; i < 256; ++i)
  {
    const float s = float(i) / 255.f;
    t[std::size_t(i)] = { brightness * s, brightness * (1 - s), brightness * 0.5f,
      s < 0.3f ? 0.f : opacity * (s - 0.3f) / 0.7f };
  }
  return t;
}

inline PlainCamera ToPlain(const PixelCamera& c)
{
  PlainCamera p{};
  for (int a = 0; a < 3; ++a)
    p.Eye[a] = c.Position[a], p.Focus[a] = c.FocalPoint[a], p.Up[a] = c.ViewUp[a];
  p.AngleDegrees = c.ViewAngle, p.Parallel = c.Parallel, p.ParallelScale = c.ParallelScale;
  p.W = c.Width, p.H = c.Height;
  return p;
}

/// Largest difference over all pixels and channels (premultiplied, [0, 1]).
inline double MaxError(const VolumeImage& a, const PlainImage& b)
{
  if (a.Width != b.W || a.Height != b.H || a.Rgba.size() != b.Rgba.size())
    return INFINITY; // not even the same size
  double m = 0;
  for (std::size_t i = 0; i < b.Rgba.size(); ++i)
    m = std::max(m, std::abs(double(a.Rgba[i]) - b.Rgba[i]));
  return m;
}

inline double TotalAlpha(const PlainImage& b)
{
  double s = 0;
  for (std::size_t i = 3; i < b.Rgba.size(); i += 4)
    s += b.Rgba[i];
  return s;
}

/// Measured (the test prints it: "largest error"): the float renderer
/// against the double reference, without early termination, over every
/// case below: 3.2e-7 unshaded, 5.9e-7 shaded (premultiplied RGBA in
/// [0, 1]). The tolerance is 5 to 10 times that, and 15,000 times below the
/// smallest wrong picture's error (4.5e-2, samples half a step off; 1/255
/// would be 3.9e-3). With early termination at opacity tau a ray may stop
/// with 1 - tau of transmittance left: at most that much more is allowed.
constexpr double Tolerance = 3e-6;

} // namespace raysuite::tv::plain
