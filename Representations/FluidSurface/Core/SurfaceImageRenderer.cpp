// SPDX-License-Identifier: BSD-3-Clause
#include "SurfaceImageRenderer.h"

#include "PixelCamera.h"

#include <Eigen/Dense>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace raysuite::fluid
{

namespace
{
// Stable per-pixel random numbers (splitmix64): the same picture each frame.
double Random(std::uint64_t& state)
{
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

// Fraction of cosine-weighted hemisphere rays around n that escape.
double AmbientOcclusion(const FluidSurfaceRayCaster& caster, const Eigen::Vector3d& x,
  const Eigen::Vector3d& n, const SurfaceShading& shading, double epsilon, std::uint64_t seed,
  RayCounters& counters)
{
  const Eigen::Vector3d helper =
    std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = n.cross(helper).normalized(), v = n.cross(u);
  const Eigen::Vector3d start = x + epsilon * n;
  int open = 0;
  for (int s = 0; s < shading.AmbientOcclusionSamples; ++s)
  {
    const double r1 = Random(seed), r2 = Random(seed);
    const double phi = 2.0 * M_PI * r1, sr = std::sqrt(r2);
    const Eigen::Vector3d d =
      std::cos(phi) * sr * u + std::sin(phi) * sr * v + std::sqrt(1.0 - r2) * n;
    ++counters.AmbientOcclusionRays;
    // Starting a little away from the hit skips inner spheres that reach
    // through a thin surface (they would black out the pixel).
    open += !caster.Occluded(start.data(), d.data(), 0.15 * shading.AmbientOcclusionDistance,
      shading.AmbientOcclusionDistance, counters);
  }
  return double(open) / double(shading.AmbientOcclusionSamples);
}

// Colour of the interpolated attribute through the shading's table.
std::array<double, 3> MappedColor(
  const SurfaceShading& shading, const std::array<double, 3>& a, int components)
{
  double value = a[0];
  if (components > 1)
  {
    value = shading.ColorComponent >= 0
      ? a[std::min(shading.ColorComponent, components - 1)]
      : std::sqrt(a[0] * a[0] + a[1] * a[1] + (components > 2 ? a[2] * a[2] : 0.0));
  }
  double lo = shading.ColorRange[0], hi = shading.ColorRange[1];
  if (shading.ColorLogScale)
  {
    value = value > 0.0 ? std::log10(value) : -std::numeric_limits<double>::infinity();
    lo = std::log10(lo);
    hi = std::log10(hi);
  }
  if (std::isnan(value))
  {
    return { shading.NanColor[0], shading.NanColor[1], shading.NanColor[2] };
  }
  const std::size_t n = shading.ColorTable.size() / 3;
  const double u = hi > lo ? std::clamp((value - lo) / (hi - lo), 0.0, 1.0) : 0.0;
  const std::size_t k = std::min(n - 1, std::size_t(u * double(n - 1) + 0.5));
  return { shading.ColorTable[3 * k], shading.ColorTable[3 * k + 1],
    shading.ColorTable[3 * k + 2] };
}
// Lambert term of the headlight and the shadow-casting lights at a hit
// (point, normal n facing the viewer along view).
double Lighting(const FluidSurfaceRayCaster& caster, const SurfaceShading& shading,
  const Eigen::Vector3d& point, const Eigen::Vector3d& n, const Eigen::Vector3d& view,
  RayCounters& mine)
{
  const double lambert = std::abs(n.dot(view));
  if (shading.ShadowLights.empty() && shading.PointLights.empty())
  {
    return lambert;
  }
  // A light counts only where its shadow ray escapes (up to the light);
  // intensities add up as in VTK's own lighting (the light kit's sum to
  // about 1 where the key light shines).
  double lit = shading.HeadlightIntensity * lambert;
  const Eigen::Vector3d start = point + 1e-3 * shading.ShadowStart * n;
  auto light = [&](const Eigen::Vector3d& toLight, double w, double reach)
  {
    const double cosine = n.dot(toLight);
    if (cosine <= 0.0)
    {
      return; // facing away: dark without a shadow ray
    }
    ++mine.ShadowRays;
    if (!caster.Occluded(start.data(), toLight.data(), shading.ShadowStart, reach, mine) &&
      !(shading.ShadowOccluders &&
        shading.ShadowOccluders->Occluded(
          start.data(), toLight.data(), shading.ShadowStart, reach)))
    {
      lit += w * cosine;
    }
  };
  for (std::size_t l = 0; l < shading.ShadowLights.size(); ++l)
  {
    light(Eigen::Vector3d(shading.ShadowLights[l].data()), shading.ShadowLightIntensities[l],
      shading.ShadowReach);
  }
  for (std::size_t l = 0; l < shading.PointLights.size(); ++l)
  {
    const Eigen::Vector3d offset = Eigen::Vector3d(shading.PointLights[l].data()) - point;
    const double distance = offset.norm();
    const Eigen::Vector3d toLight = offset / distance;
    const bool inCone = l >= shading.PointLightAxes.size() ||
      -toLight.dot(Eigen::Vector3d(shading.PointLightAxes[l].data())) >=
        shading.PointLightConeCosines[l];
    if (distance > 0.0 && inCone)
    {
      light(toLight, shading.PointLightIntensities[l], std::min(distance, shading.ShadowReach));
    }
  }
  return std::min(lit, 1.0);
}

// The tile list of pixel (i, j) for its primary ray's first pass.
FluidSurfaceRayCaster::FrontList FrontOf(
  const ScreenTileBins& bins, int i, int j, const Eigen::Vector3d& nearPoint)
{
  FluidSurfaceRayCaster::FrontList front;
  front.Begin = bins.Begin(i, j);
  front.End = bins.End(i, j);
  front.Shift = bins.Shift(nearPoint.data());
  front.X = i;
  front.Y = j;
  return front;
}

// One frame's pixels: each pixel's ray (or layers of rays) into the image.
// What every pixel shares is made once here; Shade is all a pixel does.
class PixelShader
{
public:
  PixelShader(const FluidSurfaceRayCaster& caster, const double worldToNdc[16],
    const SurfaceShading& shading, SurfaceImage& image, const ScreenTileBins& bins,
    bool cameraInsideFluid, const float* stopDepth, const SpatialPartition::Box* domain)
    : Caster(caster)
    , WorldToNdc(worldToNdc)
    , Shading(shading)
    , Image(image)
    , Bins(bins)
    , CameraInsideFluid(cameraInsideFluid)
    , StopDepth(stopDepth)
    , Domain(domain)
    , Inverse(Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(worldToNdc).inverse())
    // Pixel centres and window depths: PixelCamera.h's conventions.
    , PixelWidth(2.0 / image.Width)
    , PixelHeight(2.0 / image.Height)
    , Mapped(!shading.ColorTable.empty() && caster.GetAttributeComponents() > 0)
    , Transparent(shading.Opacity < 1.0)
    , Opacity(std::clamp(shading.Opacity, 0.0, 1.0))
    // Behind a crossing the next one is looked for half a sampling step on:
    // the crossing was bracketed to within one step, so it cannot come back.
    , Skip(0.5 * caster.GetStepLength())
  {
  }

  void Shade(int i, int j, RayCounters& mine) const;

private:
  /// The world point at NDC (x, y, z).
  Eigen::Vector3d Unproject(double x, double y, double z) const
  {
    const Eigen::Vector4d p = Inverse * Eigen::Vector4d(x, y, z, 1.0);
    return Eigen::Vector3d(p.head<3>() / p(3));
  }
  /// The first crossing from t on (layer 0: the primary ray's, from the
  /// near plane or a face of the domain; then continuation rays).
  SurfaceHit Cross(int i, int j, int layer, bool fromFace, const Eigen::Vector3d& nearPoint,
    const Eigen::Vector3d& dir, double t, double tEnd, bool outside, RayCounters& mine) const;
  /// The colour of a crossing at point with the (outward) normal n.
  std::array<double, 3> Color(const SurfaceHit& hit, const Eigen::Vector3d& point,
    const Eigen::Vector3d& n, const Eigen::Vector3d& dir, std::size_t p, RayCounters& mine) const;

  const FluidSurfaceRayCaster& Caster;
  const double* WorldToNdc;
  const SurfaceShading& Shading;
  SurfaceImage& Image;
  const ScreenTileBins& Bins;
  const bool CameraInsideFluid;
  const float* StopDepth;
  const SpatialPartition::Box* Domain;
  const Eigen::Matrix4d Inverse;
  const double PixelWidth, PixelHeight;
  const bool Mapped, Transparent;
  const double Opacity, Skip;
};

SurfaceHit PixelShader::Cross(int i, int j, int layer, bool fromFace,
  const Eigen::Vector3d& nearPoint, const Eigen::Vector3d& dir, double t, double tEnd, bool outside,
  RayCounters& mine) const
{
  if (layer > 0)
  {
    return Caster.Continue(nearPoint.data(), dir.data(), t, tEnd, mine, outside);
  }
  if (fromFace)
  {
    FluidSurfaceRayCaster::FrontList front;
    if (Bins.IsValid())
    {
      front = FrontOf(Bins, i, j, nearPoint);
    }
    // Exits are seen from inside the fluid, and through it where it is
    // transparent (the entry's layer is a nearer domain's).
    return Caster.TraceFromDomainFace(nearPoint.data(), dir.data(), t, tEnd, mine,
      Bins.IsValid() ? &front : nullptr, CameraInsideFluid || Transparent);
  }
  if (Bins.IsValid())
  {
    return Caster.Trace(
      nearPoint.data(), dir.data(), t, tEnd, mine, outside, FrontOf(Bins, i, j, nearPoint));
  }
  return Caster.Trace(nearPoint.data(), dir.data(), t, tEnd, mine, outside);
}

std::array<double, 3> PixelShader::Color(const SurfaceHit& hit, const Eigen::Vector3d& point,
  const Eigen::Vector3d& n, const Eigen::Vector3d& dir, std::size_t p, RayCounters& mine) const
{
  double intensity = std::min(
    1.0, Shading.Ambient + Shading.Diffuse * Lighting(Caster, Shading, point, n, dir, mine));
  if (Shading.AmbientOcclusionSamples > 0)
  {
    // Occluded directions darken creases and the spaces between drops.
    const double epsilon = 1e-3 * Shading.AmbientOcclusionDistance;
    intensity *= AmbientOcclusion(Caster, point, n, Shading, epsilon, std::uint64_t(p) + 1, mine);
  }
  const std::array<double, 3> base =
    Mapped ? MappedColor(Shading, hit.Attribute, Caster.GetAttributeComponents()) : Shading.Color;
  return { std::clamp(base[0] * intensity, 0.0, 1.0), std::clamp(base[1] * intensity, 0.0, 1.0),
    std::clamp(base[2] * intensity, 0.0, 1.0) };
}

void PixelShader::Shade(int i, int j, RayCounters& mine) const
{
  const std::size_t p = std::size_t(j) * std::size_t(Image.Width) + std::size_t(i);
  if (Bins.IsValid() && Bins.Begin(i, j) == Bins.End(i, j))
  {
    ++mine.PrimaryRays; // no kernel's ellipsoid projects here: a miss, for free
    return;
  }
  const double x = PixelCenterNdc(i, PixelWidth), y = PixelCenterNdc(j, PixelHeight);
  const Eigen::Vector3d nearPoint = Unproject(x, y, -1.0);
  Eigen::Vector3d dir = Unproject(x, y, 1.0) - nearPoint;
  const double length = dir.norm();
  if (!(length > 0.0))
  {
    return;
  }
  dir /= length;
  double tEnd = length;
  if (StopDepth && StopDepth[p] < 1.0f)
  {
    // What is drawn already hides everything behind it.
    tEnd = std::min(tEnd, (Unproject(x, y, 2.0 * StopDepth[p] - 1.0) - nearPoint).dot(dir));
  }
  double rgb[3] = { 0.0, 0.0, 0.0 }, alpha = 0.0, t = 0.0;
  if (Domain && !SpatialPartition::Clip(*Domain, nearPoint.data(), dir.data(), t, tEnd))
  {
    return; // another rank's part of space
  }
  // Entered at a face of the domain, not at the near plane: the ray may
  // start inside the fluid there.
  const bool fromFace = t > 0.0;
  bool outside = !CameraInsideFluid;
  for (int layer = 0; layer < Shading.MaxLayers && t < tEnd; ++layer)
  {
    const SurfaceHit hit = Cross(i, j, layer, fromFace, nearPoint, dir, t, tEnd, outside, mine);
    if (!hit.Hit)
    {
      break;
    }
    const Eigen::Vector3d point = nearPoint + hit.T * dir;
    if (layer == 0)
    {
      Image.Depth[p] = float(WindowDepth(WorldToNdc, point.data()));
    }
    Eigen::Vector3d n(hit.Normal[0], hit.Normal[1], hit.Normal[2]);
    // An outward normal against the ray: this crossing enters the fluid.
    const double facing = n.dot(dir);
    outside = facing == 0.0 ? !outside : facing > 0.0;
    if (facing > 0.0)
    {
      n = -n; // two-sided: face the camera
    }
    const std::array<double, 3> color = Color(hit, point, n, dir, p, mine);
    const double w = Transparent ? (1.0 - alpha) * Opacity : 1.0;
    for (int c = 0; c < 3; ++c)
    {
      rgb[c] += w * color[c];
    }
    alpha += w;
    if (!Transparent || alpha >= Shading.OpacityCutoff)
    {
      break;
    }
    t = hit.T + Skip;
  }
  for (int c = 0; c < 3; ++c)
  {
    Image.RGBA[4 * p + c] = std::uint8_t(std::lround(255.0 * std::clamp(rgb[c], 0.0, 1.0)));
  }
  Image.RGBA[4 * p + 3] = std::uint8_t(std::lround(255.0 * std::clamp(alpha, 0.0, 1.0)));
}
} // namespace

SurfaceImage SurfaceImageRenderer::Render(const FluidSurfaceRayCaster& caster,
  const double worldToNdc[16], int width, int height, const SurfaceShading& shading,
  bool cameraInsideFluid, const float* stopDepth, int rowOffset, int rowStride,
  const SpatialPartition::Box* domain)
{
  SurfaceImage image;
  ScreenTileBins bins;
  Render(caster, worldToNdc, width, height, shading, image, bins, cameraInsideFluid, stopDepth,
    rowOffset, rowStride, domain);
  return image;
}

void SurfaceImageRenderer::Render(const FluidSurfaceRayCaster& caster, const double worldToNdc[16],
  int width, int height, const SurfaceShading& shading, SurfaceImage& image, ScreenTileBins& bins,
  bool cameraInsideFluid, const float* stopDepth, int rowOffset, int rowStride,
  const SpatialPartition::Box* domain)
{
  image.Counters = RayCounters{};
  image.Width = std::max(width, 0);
  image.Height = std::max(height, 0);
  const std::size_t pixels = std::size_t(image.Width) * std::size_t(image.Height);
  image.RGBA.assign(4 * pixels, 0);
  image.Depth.assign(pixels, 1.0f);
  if (pixels == 0)
  {
    bins.Discard();
    return;
  }
  rowStride = std::max(rowStride, 1);

  // Primary rays that start outside the fluid take their kernels from
  // per-tile front-to-back lists instead of the BVH.
  const SurfaceSettings& settings = caster.GetSettings();
  // Where kernels are more than half the pixels (1M particles at 960x540),
  // building the lists costs more than the traversals they save (0.90x
  // there at e91cf56, which used them; 1.18x at 1920x1080: Benchmarks.md).
  if (settings.OffsetCulling && settings.ScreenTileSize > 0 && !cameraInsideFluid &&
    2 * caster.GetNumberOfKernels() <= pixels)
  {
    bins.Build(caster, worldToNdc, image.Width, image.Height, settings.ScreenTileSize);
  }
  else
  {
    bins.Discard();
  }
  const PixelShader shader(
    caster, worldToNdc, shading, image, bins, cameraInsideFluid, stopDepth, domain);

  tbb::enumerable_thread_specific<RayCounters> counters;
  if (bins.IsValid())
  {
    // Tile by tile: the rays of one tile walk the same list one after the
    // other while it and its kernels are in cache (row by row, a row of
    // tiles' lists did not fit).
    const int ts = settings.ScreenTileSize;
    const int tilesX = (image.Width + ts - 1) / ts, tilesY = (image.Height + ts - 1) / ts;
    tbb::parallel_for(tbb::blocked_range<int>(0, tilesX * tilesY),
      [&](const tbb::blocked_range<int>& range)
      {
        RayCounters& mine = counters.local();
        for (int t = range.begin(); t < range.end(); ++t)
        {
          const int i0 = (t % tilesX) * ts, j0 = (t / tilesX) * ts;
          for (int j = j0; j < std::min(j0 + ts, image.Height); ++j)
          {
            if (j < rowOffset || (j - rowOffset) % rowStride != 0)
            {
              continue; // another rank's row
            }
            for (int i = i0; i < std::min(i0 + ts, image.Width); ++i)
            {
              shader.Shade(i, j, mine);
            }
          }
        }
      });
  }
  else
  {
    const int rows = (image.Height - rowOffset + rowStride - 1) / rowStride;
    tbb::parallel_for(tbb::blocked_range<int>(0, std::max(rows, 0)),
      [&](const tbb::blocked_range<int>& range)
      {
        RayCounters& mine = counters.local();
        for (int r = range.begin(); r < range.end(); ++r)
        {
          for (int i = 0; i < image.Width; ++i)
          {
            shader.Shade(i, rowOffset + r * rowStride, mine);
          }
        }
      });
  }
  for (const RayCounters& c : counters)
  {
    image.Counters += c;
  }
}

} // namespace raysuite::fluid
