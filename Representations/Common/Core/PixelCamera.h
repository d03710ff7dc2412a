// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The camera and pixel conventions of every RaySuite ray caster (Task
// Volume, the Fluid Surface, the layered depth images), VTK-free and
// header-only so that the per-pixel functions inline into the casters' loops.
// Documentation/Development.md ("Camera and pixel rays") states them; the
// test PixelCamera.* checks them against vtkCamera's own matrices.

#include <algorithm>
#include <cmath>
#include <stdexcept>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace raysuite
{

/// Normalized device coordinate, in [-1, 1], of the centre of pixel i when a
/// pixel is pixelSize = 2 / n wide: pixel 0's centre at -1 + 1 / n, row 0 at
/// the bottom (OpenGL's and VTK's window coordinates).
inline double PixelCenterNdc(int i, double pixelSize)
{
  return (i + 0.5) * pixelSize - 1;
}

/// The inverse, in pixels: 0.5 at the first pixel's centre, n at the far
/// edge of the last pixel.
inline double NdcToPixel(double ndc, int n)
{
  return (ndc + 1) * 0.5 * n;
}

/// Window depth in [0, 1] of a world point under a row-major world -> NDC
/// matrix with z in [-1, 1] (VTK's composite projection, OpenGL's depth
/// range): what the depth buffer holds there.
inline double WindowDepth(const double worldToNdc[16], const double point[3])
{
  const double* m = worldToNdc;
  const double z = m[8] * point[0] + m[9] * point[1] + m[10] * point[2] + m[11];
  const double w = m[12] * point[0] + m[13] * point[1] + m[14] * point[2] + m[15];
  return std::clamp(0.5 * z / w + 0.5, 0.0, 1.0);
}

/// VTK's view axes: forward (unit, from position to focal point), right =
/// forward x view up (unit) and up = right x forward, the camera's x, y and
/// -z. false (the axes zero) where position equals focal point or view up is
/// parallel to the view direction.
inline bool ViewAxes(const double position[3], const double focalPoint[3], const double viewUp[3],
  double forward[3], double right[3], double up[3])
{
  double n = 0;
  for (int a = 0; a < 3; ++a)
  {
    forward[a] = focalPoint[a] - position[a];
    n += forward[a] * forward[a];
  }
  n = std::sqrt(n);
  for (int a = 0; a < 3; ++a)
    forward[a] = n > 0 ? forward[a] / n : 0;
  const double* u = viewUp;
  right[0] = forward[1] * u[2] - forward[2] * u[1];
  right[1] = forward[2] * u[0] - forward[0] * u[2];
  right[2] = forward[0] * u[1] - forward[1] * u[0];
  const double r = std::sqrt(right[0] * right[0] + right[1] * right[1] + right[2] * right[2]);
  for (int a = 0; a < 3; ++a)
    right[a] = r > 0 ? right[a] / r : 0;
  up[0] = right[1] * forward[2] - right[2] * forward[1];
  up[1] = right[2] * forward[0] - right[0] * forward[2];
  up[2] = right[0] * forward[1] - right[1] * forward[0];
  return n > 0 && r > 0;
}

/// A pinhole or parallel camera (vtkCamera's parameters) over an image of
/// Width x Height pixels, and its primary rays: one through the centre of
/// each pixel, row 0 at the bottom. Ray parameters t are distances from the
/// eye (perspective) or from the image plane through the eye (parallel), so
/// sample k of every ray sits at t = k * step whatever block it falls in.
struct PixelCamera
{
  double Position[3] = { 0, 0, 1 }, FocalPoint[3] = { 0, 0, 0 }, ViewUp[3] = { 0, 1, 0 };
  double ViewAngle = 30; ///< vertical, degrees
  bool Parallel = false;
  double ParallelScale = 1; ///< half height (parallel)
  /// VTK's window centre: the image window shifted by this many half
  /// widths / heights. ParaView's screenshots larger than the view render
  /// tiles this way (a narrower angle, a shifted window per tile).
  double WindowCenter[2] = { 0, 0 };
  int Width = 1, Height = 1;

  /// What the rays of one image share, made once per frame.
  struct Frame
  {
    double Forward[3], Right[3], Up[3];
    double HalfHeight,
      Aspect; ///< of the window on the plane at distance 1 (parallel: in world units)
    double PixelWidth, PixelHeight; ///< 2 / Width, 2 / Height
    double CenterU, CenterV;        ///< WindowCenter
  };

  /// Throws std::invalid_argument for a degenerate camera or an empty image.
  Frame MakeFrame() const
  {
    Frame f{};
    if (Width < 1 || Height < 1)
      throw std::invalid_argument("the image is empty");
    if (!ViewAxes(Position, FocalPoint, ViewUp, f.Forward, f.Right, f.Up))
      throw std::invalid_argument(
        "camera position equals its focal point, or its view up is parallel to the "
        "view direction");
    f.HalfHeight = Parallel ? ParallelScale : std::tan(ViewAngle * M_PI / 360.0);
    f.Aspect = double(Width) / double(Height);
    f.PixelWidth = 2.0 / double(Width);
    f.PixelHeight = 2.0 / double(Height);
    f.CenterU = WindowCenter[0];
    f.CenterV = WindowCenter[1];
    if (!(f.HalfHeight > 0) || !std::isfinite(f.HalfHeight))
      throw std::invalid_argument("camera view angle or parallel scale must be positive");
    return f;
  }

  /// Image plane coordinates (at distance 1, perspective; in world units,
  /// parallel) of the centre of column x / row y.
  static double PlaneU(const Frame& f, int x)
  {
    return (PixelCenterNdc(x, f.PixelWidth) + f.CenterU) * f.HalfHeight * f.Aspect;
  }
  static double PlaneV(const Frame& f, int y)
  {
    return (PixelCenterNdc(y, f.PixelHeight) + f.CenterV) * f.HalfHeight;
  }

  /// The pixel coordinates (in pixels, 0.5 at the first pixel's centre) of
  /// a point at (u, v) on the image plane (perspective: u / z, v / z of the
  /// point in the camera frame; parallel: u, v): PlaneU/PlaneV's inverse.
  void PlaneToPixel(const Frame& f, double u, double v, double& px, double& py) const
  {
    px = NdcToPixel(u / (f.HalfHeight * f.Aspect) - f.CenterU, Width);
    py = NdcToPixel(v / f.HalfHeight - f.CenterV, Height);
  }

  /// The ray through pixel (x, y): origin o, unit direction d.
  void Ray(const Frame& f, int x, int y, double o[3], double d[3]) const
  {
    const double u = PlaneU(f, x), v = PlaneV(f, y);
    double n = 0;
    for (int a = 0; a < 3; ++a)
    {
      if (Parallel)
      {
        o[a] = Position[a] + u * f.Right[a] + v * f.Up[a];
        d[a] = f.Forward[a];
      }
      else
      {
        o[a] = Position[a];
        d[a] = f.Forward[a] + u * f.Right[a] + v * f.Up[a];
      }
      n += d[a] * d[a];
    }
    n = 1.0 / std::sqrt(n);
    for (int a = 0; a < 3; ++a)
      d[a] *= n;
  }

#if defined(__x86_64__) || defined(__i386__)
  /// Ray for the 4 pixels x..x+3 of row y (AVX2), operation for operation
  /// in Ray's order (no fused multiply-add): the same bits as 4 calls.
  __attribute__((target("avx2"))) void RaysOf4(
    const Frame& f, int x, int y, __m256d o[3], __m256d d[3]) const
  {
    const __m256d px = _mm256_add_pd(_mm256_set_pd(x + 3, x + 2, x + 1, x), _mm256_set1_pd(0.5));
    const __m256d ndc =
      _mm256_sub_pd(_mm256_mul_pd(px, _mm256_set1_pd(f.PixelWidth)), _mm256_set1_pd(1.0));
    const __m256d u = _mm256_mul_pd(
      _mm256_mul_pd(_mm256_add_pd(ndc, _mm256_set1_pd(f.CenterU)), _mm256_set1_pd(f.HalfHeight)),
      _mm256_set1_pd(f.Aspect));
    const double v = PlaneV(f, y);
    __m256d n = _mm256_setzero_pd();
    for (int a = 0; a < 3; ++a)
    {
      const __m256d across = _mm256_mul_pd(u, _mm256_set1_pd(f.Right[a]));
      if (Parallel)
      {
        o[a] = _mm256_add_pd(
          _mm256_add_pd(_mm256_set1_pd(Position[a]), across), _mm256_set1_pd(v * f.Up[a]));
        d[a] = _mm256_set1_pd(f.Forward[a]);
      }
      else
      {
        o[a] = _mm256_set1_pd(Position[a]);
        d[a] = _mm256_add_pd(
          _mm256_add_pd(_mm256_set1_pd(f.Forward[a]), across), _mm256_set1_pd(v * f.Up[a]));
      }
      n = _mm256_add_pd(n, _mm256_mul_pd(d[a], d[a]));
    }
    n = _mm256_div_pd(_mm256_set1_pd(1.0), _mm256_sqrt_pd(n));
    for (int a = 0; a < 3; ++a)
      d[a] = _mm256_mul_pd(d[a], n);
  }
#endif
};

} // namespace raysuite
