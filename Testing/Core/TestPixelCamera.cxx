// SPDX-License-Identifier: BSD-3-Clause
// The ray casters' camera conventions (PixelCamera.h) against VTK's own
// vtkCamera: every pixel's ray must project, through the composite
// projection matrix VTK draws with, onto that pixel's centre (row 0 at the
// bottom), perspective and parallel, with a window centre, and tiles of a
// larger image (a narrower window shifted by the window centre, as
// ParaView's large screenshots render) must cast the larger image's rays.
#include "PixelCamera.h"
#include "RaySuiteVtkCamera.h"

#include "vtkCamera.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

namespace
{
using raysuite::PixelCamera;

struct Scene
{
  double Position[3], FocalPoint[3], ViewUp[3];
  bool Parallel;
  double ViewAngle, ParallelScale;
  double WindowCenter[2];
  int Width, Height;
};

const Scene Scenes[] = {
  { { 0, 0, 5 }, { 0, 0, 0 }, { 0, 1, 0 }, false, 30, 1, { 0, 0 }, 64, 48 },
  { { 3, -4, 2.5 }, { 0.5, 0.2, -0.3 }, { 0.1, 0.3, 1 }, false, 47, 1, { 0, 0 }, 37, 23 },
  { { 3, -4, 2.5 }, { 0.5, 0.2, -0.3 }, { 0.1, 0.3, 1 }, false, 20, 1, { 0.5, -0.25 }, 31, 40 },
  { { -20, 1, 3 }, { 4, 5, 6 }, { 0, 0, 1 }, true, 30, 2.5, { 0, 0 }, 33, 17 },
  { { -20, 1, 3 }, { 4, 5, 6 }, { 0, 0, 1 }, true, 30, 2.5, { -1, 0.5 }, 20, 30 },
  { { 1, 2, 3 }, { 1.5, 2, 3 }, { 0, 1, 0 }, false, 60, 1, { 0, 0 }, 1, 1 },
};

vtkNew<vtkCamera> VtkCameraOf(const Scene& s)
{
  vtkNew<vtkCamera> c;
  c->SetPosition(s.Position);
  c->SetFocalPoint(s.FocalPoint);
  c->SetViewUp(s.ViewUp);
  c->SetParallelProjection(s.Parallel);
  c->SetViewAngle(s.ViewAngle);
  c->SetParallelScale(s.ParallelScale);
  c->SetWindowCenter(s.WindowCenter[0], s.WindowCenter[1]);
  c->SetClippingRange(0.5, 60);
  return c;
}

/// NDC (x, y, z) of a world point under a row-major world -> NDC matrix.
void Project(const double m[16], const double p[3], double ndc[3])
{
  double h[4];
  for (int r = 0; r < 4; ++r)
    h[r] = m[4 * r] * p[0] + m[4 * r + 1] * p[1] + m[4 * r + 2] * p[2] + m[4 * r + 3];
  for (int a = 0; a < 3; ++a)
    ndc[a] = h[a] / h[3];
}

/// The largest distance, in NDC, between where VTK projects two points of
/// pixel (x, y)'s ray (t = 1 and t = 20) and where the convention under test
/// says that pixel's centre is.
double WorstOffset(const Scene& s,
  const std::function<void(
    const PixelCamera&, const PixelCamera::Frame&, int, int, double*, double*)>& ray,
  const std::function<double(int, int)>& centreX, const std::function<double(int, int)>& centreY)
{
  vtkNew<vtkCamera> vtk = VtkCameraOf(s);
  const PixelCamera camera = raysuite::CameraOf(vtk, s.Width, s.Height);
  const PixelCamera::Frame frame = camera.MakeFrame();
  double m[16];
  vtkMatrix4x4::DeepCopy(
    m, vtk->GetCompositeProjectionTransformMatrix(double(s.Width) / double(s.Height), -1, 1));
  double worst = 0;
  for (int y = 0; y < s.Height; ++y)
    for (int x = 0; x < s.Width; ++x)
    {
      double o[3], d[3];
      ray(camera, frame, x, y, o, d);
      for (const double t : { 1.0, 20.0 })
      {
        const double p[3] = { o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2] };
        double ndc[3];
        Project(m, p, ndc);
        worst = std::max({ worst, std::abs(ndc[0] - centreX(x, s.Width)),
          std::abs(ndc[1] - centreY(y, s.Height)) });
      }
    }
  return worst;
}

// The pixel centre in NDC written out plainly: pixel i of n covers
// [-1 + 2 i / n, -1 + 2 (i + 1) / n].
double Centre(int i, int n)
{
  return -1.0 + (2.0 * i + 1.0) / n;
}

void TheRay(const PixelCamera& c, const PixelCamera::Frame& f, int x, int y, double* o, double* d)
{
  c.Ray(f, x, y, o, d);
}

// Measured 5.9e-15 (a few ulps of the NDC coordinates): the tolerance
// leaves 170x; the controls below are off by 0.05 to 2.
constexpr double Tolerance = 1e-12;
} // namespace

TEST(PixelCamera, RaysProjectOntoTheirPixelCentresUnderVtksMatrix)
{
  double measured = 0;
  for (const Scene& s : Scenes)
  {
    const double worst = WorstOffset(s, TheRay, Centre, Centre);
    measured = std::max(measured, worst);
    EXPECT_LE(worst, Tolerance) << (s.Parallel ? "parallel" : "perspective") << " " << s.Width
                                << "x" << s.Height << " window centre " << s.WindowCenter[0] << ", "
                                << s.WindowCenter[1];
  }
  std::printf("largest NDC offset from VTK's projection: %.3g\n", measured);
}

TEST(PixelCamera, WrongConventionsFailTheTolerance)
{
  // Negative controls, each a plausible mistake: pixel corners instead of
  // centres, rows from the top, the window centre ignored. Each must be off
  // by far more than the tolerance for some camera.
  auto corner = [](int i, int n) { return -1.0 + 2.0 * i / n; };
  auto fromTop = [](int i, int n) { return Centre(n - 1 - i, n); };
  double cornerOff = 0, topOff = 0, centreOff = 0;
  for (const Scene& s : Scenes)
  {
    if (s.Width > 1)
    {
      cornerOff = std::max(cornerOff, WorstOffset(s, TheRay, corner, Centre));
      topOff = std::max(topOff, WorstOffset(s, TheRay, Centre, fromTop));
    }
    Scene ignored = s;
    ignored.WindowCenter[0] = ignored.WindowCenter[1] = 0;
    // The rays of a camera without window centre against VTK's with it.
    auto rayWithout = [&ignored](const PixelCamera& c, const PixelCamera::Frame&, int x, int y,
                        double* o, double* d)
    {
      PixelCamera plain = c;
      plain.WindowCenter[0] = ignored.WindowCenter[0],
      plain.WindowCenter[1] = ignored.WindowCenter[1];
      plain.Ray(plain.MakeFrame(), x, y, o, d);
    };
    centreOff = std::max(centreOff, WorstOffset(s, rayWithout, Centre, Centre));
  }
  std::printf("controls: corners %.3g, rows from the top %.3g, window centre ignored %.3g\n",
    cornerOff, topOff, centreOff);
  EXPECT_GT(cornerOff, 1e6 * Tolerance);
  EXPECT_GT(topOff, 1e6 * Tolerance);
  EXPECT_GT(centreOff, 1e6 * Tolerance);
}

TEST(PixelCamera, PlaneToPixelInvertsTheRays)
{
  for (const Scene& s : Scenes)
  {
    vtkNew<vtkCamera> vtk = VtkCameraOf(s);
    const PixelCamera camera = raysuite::CameraOf(vtk, s.Width, s.Height);
    const PixelCamera::Frame f = camera.MakeFrame();
    for (int y = 0; y < s.Height; y += 3)
      for (int x = 0; x < s.Width; x += 3)
      {
        double o[3], d[3], p[3], rel[3];
        camera.Ray(f, x, y, o, d);
        for (int a = 0; a < 3; ++a)
          p[a] = o[a] + 7 * d[a], rel[a] = p[a] - camera.Position[a];
        const double u = rel[0] * f.Right[0] + rel[1] * f.Right[1] + rel[2] * f.Right[2];
        const double v = rel[0] * f.Up[0] + rel[1] * f.Up[1] + rel[2] * f.Up[2];
        const double z = rel[0] * f.Forward[0] + rel[1] * f.Forward[1] + rel[2] * f.Forward[2];
        double px, py;
        camera.PlaneToPixel(f, s.Parallel ? u : u / z, s.Parallel ? v : v / z, px, py);
        EXPECT_NEAR(px, x + 0.5, 1e-9);
        EXPECT_NEAR(py, y + 0.5, 1e-9);
      }
  }
}

TEST(PixelCamera, WindowDepthIsVtksDepthRange)
{
  // The clipping range maps to window depths 0 and 1 along the view axis.
  for (const bool parallel : { false, true })
  {
    Scene s = Scenes[1];
    s.Parallel = parallel;
    vtkNew<vtkCamera> vtk = VtkCameraOf(s);
    double m[16];
    vtkMatrix4x4::DeepCopy(
      m, vtk->GetCompositeProjectionTransformMatrix(double(s.Width) / s.Height, -1, 1));
    const PixelCamera camera = raysuite::CameraOf(vtk, s.Width, s.Height);
    const PixelCamera::Frame f = camera.MakeFrame();
    double range[2];
    vtk->GetClippingRange(range);
    for (int k = 0; k < 2; ++k)
    {
      double p[3];
      for (int a = 0; a < 3; ++a)
        p[a] = camera.Position[a] + range[k] * f.Forward[a];
      EXPECT_NEAR(raysuite::WindowDepth(m, p), double(k), 1e-12);
    }
  }
}

TEST(PixelCamera, TilesOfALargerImageCastItsRays)
{
  // A 2 x 3 tiling of a whole image: tile (i, j) has the whole window's
  // half size over the tile count and a window centre shifted to the tile.
  for (const bool parallel : { false, true })
  {
    PixelCamera whole;
    const double position[3] = { 3, -4, 2.5 }, focal[3] = { 0.5, 0.2, -0.3 },
                 up[3] = { 0.1, 0.3, 1 };
    std::copy(position, position + 3, whole.Position);
    std::copy(focal, focal + 3, whole.FocalPoint);
    std::copy(up, up + 3, whole.ViewUp);
    whole.Parallel = parallel;
    whole.ParallelScale = 1.7;
    whole.ViewAngle = 40;
    const int tilesX = 2, tilesY = 3, tw = 13, th = 9;
    whole.Width = tilesX * tw, whole.Height = tilesY * th;
    const PixelCamera::Frame wf = whole.MakeFrame();
    double worst = 0;
    for (int j = 0; j < tilesY; ++j)
      for (int i = 0; i < tilesX; ++i)
      {
        PixelCamera tile = whole;
        tile.Width = tw, tile.Height = th;
        // The tile's window is 1 / tilesY of the whole's height (and so of
        // its width: the aspect is the same).
        if (parallel)
          tile.ParallelScale = whole.ParallelScale / tilesY;
        else
          tile.ViewAngle =
            2 * std::atan(std::tan(whole.ViewAngle * M_PI / 360) / tilesY) * 180 / M_PI;
        tile.WindowCenter[0] = 2.0 * i + 1 - tilesX;
        tile.WindowCenter[1] = 2.0 * j + 1 - tilesY;
        const PixelCamera::Frame tf = tile.MakeFrame();
        for (int y = 0; y < th; ++y)
          for (int x = 0; x < tw; ++x)
          {
            double o[3], d[3], wo[3], wd[3];
            tile.Ray(tf, x, y, o, d);
            whole.Ray(wf, i * tw + x, j * th + y, wo, wd);
            for (int a = 0; a < 3; ++a)
              worst = std::max({ worst, std::abs(o[a] - wo[a]), std::abs(d[a] - wd[a]) });
          }
      }
    std::printf(
      "%s tiles against the whole image: %.3g\n", parallel ? "parallel" : "perspective", worst);
    EXPECT_LE(worst, 1e-12) << (parallel ? "parallel" : "perspective");
  }
}

TEST(PixelCamera, ConversionKeepsVtksParameters)
{
  const Scene& s = Scenes[4];
  vtkNew<vtkCamera> vtk = VtkCameraOf(s);
  const PixelCamera c = raysuite::CameraOf(vtk, 11, 7);
  for (int a = 0; a < 3; ++a)
  {
    EXPECT_EQ(c.Position[a], s.Position[a]);
    EXPECT_EQ(c.FocalPoint[a], s.FocalPoint[a]);
  }
  EXPECT_EQ(c.Parallel, s.Parallel);
  EXPECT_EQ(c.ParallelScale, s.ParallelScale);
  EXPECT_EQ(c.WindowCenter[0], s.WindowCenter[0]);
  EXPECT_EQ(c.WindowCenter[1], s.WindowCenter[1]);
  EXPECT_EQ(c.Width, 11);
  EXPECT_EQ(c.Height, 7);
}

TEST(PixelCamera, DegenerateCamerasAreRefused)
{
  PixelCamera c;
  c.FocalPoint[0] = c.Position[0], c.FocalPoint[1] = c.Position[1], c.FocalPoint[2] = c.Position[2];
  EXPECT_THROW(c.MakeFrame(), std::invalid_argument);
  c = PixelCamera();
  c.ViewUp[0] = 0, c.ViewUp[1] = 0, c.ViewUp[2] = 1; // along the view direction
  EXPECT_THROW(c.MakeFrame(), std::invalid_argument);
  c = PixelCamera();
  c.Width = 0;
  EXPECT_THROW(c.MakeFrame(), std::invalid_argument);
  c = PixelCamera();
  c.Parallel = true, c.ParallelScale = 0;
  EXPECT_THROW(c.MakeFrame(), std::invalid_argument);
}
