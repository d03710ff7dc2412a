// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>
#include <stdexcept>

namespace raysuite::tv
{

/// A pinhole or parallel camera (VTK's conventions) and its primary rays:
/// one through the centre of each pixel, row 0 at the bottom. Ray
/// parameters t are distances from the eye (perspective) or from the image
/// plane through the eye (parallel), so sample k of every ray sits at
/// t = k * step whatever block it falls in: one lattice for the whole volume.
struct VolumeCamera
{
  double Position[3] = { 0, 0, 1 }, FocalPoint[3] = { 0, 0, 0 }, ViewUp[3] = { 0, 1, 0 };
  double ViewAngle = 30;      ///< vertical, degrees
  bool Parallel = false;
  double ParallelScale = 1;   ///< half height (parallel)
  /// VTK's window centre: the image window shifted by this many half
  /// widths / heights. ParaView's screenshots larger than the view render
  /// tiles this way (a narrower angle, a shifted window per tile).
  double WindowCenter[2] = { 0, 0 };
  int Width = 1, Height = 1;

  struct Frame
  {
    double Forward[3], Right[3], Up[3];
    double HalfHeight, Aspect;
    double PixelWidth, PixelHeight; ///< 2 / Width, 2 / Height
    double CenterU, CenterV;        ///< WindowCenter
  };

  Frame MakeFrame() const
  {
    Frame f{};
    double n = 0;
    for (int a = 0; a < 3; ++a)
    {
      f.Forward[a] = FocalPoint[a] - Position[a];
      n += f.Forward[a] * f.Forward[a];
    }
    n = std::sqrt(n);
    if (!(n > 0) || Width < 1 || Height < 1)
      throw std::invalid_argument("camera position equals its focal point, or the image is empty");
    for (double& c : f.Forward)
      c /= n;
    // Right = forward x up, up = right x forward.
    const double* u = ViewUp;
    f.Right[0] = f.Forward[1] * u[2] - f.Forward[2] * u[1];
    f.Right[1] = f.Forward[2] * u[0] - f.Forward[0] * u[2];
    f.Right[2] = f.Forward[0] * u[1] - f.Forward[1] * u[0];
    n = std::sqrt(f.Right[0] * f.Right[0] + f.Right[1] * f.Right[1] + f.Right[2] * f.Right[2]);
    if (!(n > 0))
      throw std::invalid_argument("camera view up is parallel to the view direction");
    for (double& c : f.Right)
      c /= n;
    f.Up[0] = f.Right[1] * f.Forward[2] - f.Right[2] * f.Forward[1];
    f.Up[1] = f.Right[2] * f.Forward[0] - f.Right[0] * f.Forward[2];
    f.Up[2] = f.Right[0] * f.Forward[1] - f.Right[1] * f.Forward[0];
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

  /// The pixel coordinates (in pixels, 0.5 at the first pixel's centre) of
  /// a point at (u, v) on the image plane at distance 1 (perspective: u / z,
  /// v / z of the point in the camera frame; parallel: u, v): Ray's inverse.
  void PlaneToPixel(const Frame& f, double u, double v, double& px, double& py) const
  {
    px = (u / (f.HalfHeight * f.Aspect) - f.CenterU + 1) * 0.5 * Width;
    py = (v / f.HalfHeight - f.CenterV + 1) * 0.5 * Height;
  }

  /// The ray through pixel (x, y): origin o, unit direction d.
  void Ray(const Frame& f, int x, int y, double o[3], double d[3]) const
  {
    const double u = ((x + 0.5) * f.PixelWidth - 1 + f.CenterU) * f.HalfHeight * f.Aspect;
    const double v = ((y + 0.5) * f.PixelHeight - 1 + f.CenterV) * f.HalfHeight;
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
};

} // namespace raysuite::tv
