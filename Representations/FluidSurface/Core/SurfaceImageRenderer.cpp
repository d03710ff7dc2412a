// SPDX-License-Identifier: BSD-3-Clause
#include "SurfaceImageRenderer.h"

#include <Eigen/Dense>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace raysuite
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
  const Eigen::Vector3d helper = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = n.cross(helper).normalized(), v = n.cross(u);
  const Eigen::Vector3d start = x + epsilon * n;
  int open = 0;
  for (int s = 0; s < shading.AmbientOcclusionSamples; ++s)
  {
    const double r1 = Random(seed), r2 = Random(seed);
    const double phi = 2.0 * M_PI * r1, sr = std::sqrt(r2);
    const Eigen::Vector3d d = std::cos(phi) * sr * u + std::sin(phi) * sr * v + std::sqrt(1.0 - r2) * n;
    ++counters.AmbientOcclusionRays;
    // Starting a little away from the hit skips inner spheres that reach
    // through a thin surface (they would black out the pixel).
    open += !caster.Occluded(start.data(), d.data(), 0.15 * shading.AmbientOcclusionDistance,
      shading.AmbientOcclusionDistance, counters);
  }
  return double(open) / double(shading.AmbientOcclusionSamples);
}
} // namespace

SurfaceImage SurfaceImageRenderer::Render(const FluidSurfaceRayCaster& caster,
  const double worldToNdc[16], int width, int height, const SurfaceShading& shading,
  bool cameraInsideFluid)
{
  SurfaceImage image;
  image.Width = std::max(width, 0);
  image.Height = std::max(height, 0);
  const std::size_t pixels = std::size_t(image.Width) * std::size_t(image.Height);
  image.RGBA.assign(4 * pixels, 0);
  image.Depth.assign(pixels, 1.0f);
  image.Intensity.assign(pixels, 0.0f);
  image.AttributeComponents = caster.GetAttributeComponents();
  image.Attribute.assign(pixels * std::size_t(image.AttributeComponents), 0.0);
  if (pixels == 0)
  {
    return image;
  }
  const Eigen::Matrix4d m = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(worldToNdc);
  const Eigen::Matrix4d inverse = m.inverse();
  auto unproject = [&inverse](double x, double y, double z) {
    const Eigen::Vector4d p = inverse * Eigen::Vector4d(x, y, z, 1.0);
    return Eigen::Vector3d(p.head<3>() / p(3));
  };

  tbb::enumerable_thread_specific<RayCounters> counters;
  tbb::parallel_for(tbb::blocked_range<int>(0, image.Height), [&](const tbb::blocked_range<int>& rows) {
    RayCounters& mine = counters.local();
    for (int j = rows.begin(); j < rows.end(); ++j)
    {
      for (int i = 0; i < image.Width; ++i)
      {
        const double x = 2.0 * (i + 0.5) / image.Width - 1.0;
        const double y = 2.0 * (j + 0.5) / image.Height - 1.0;
        const Eigen::Vector3d nearPoint = unproject(x, y, -1.0);
        const Eigen::Vector3d dir = unproject(x, y, 1.0) - nearPoint; // t in [0, 1]
        const SurfaceHit hit = caster.Trace(nearPoint.data(), dir.data(), 0.0, 1.0, mine, !cameraInsideFluid);
        if (!hit.Hit)
        {
          continue;
        }
        const std::size_t p = std::size_t(j) * std::size_t(image.Width) + std::size_t(i);
        const Eigen::Vector3d point = nearPoint + hit.T * dir;
        const Eigen::Vector4d ndc = m * Eigen::Vector4d(point(0), point(1), point(2), 1.0);
        image.Depth[p] = float(std::clamp(0.5 * ndc(2) / ndc(3) + 0.5, 0.0, 1.0));
        // Headlight: light along the view ray; two-sided normals.
        Eigen::Vector3d n(hit.Normal[0], hit.Normal[1], hit.Normal[2]);
        const Eigen::Vector3d view = dir.normalized();
        if (n.dot(view) > 0.0)
        {
          n = -n; // face the camera
        }
        double lambert = std::abs(n.dot(view));
        if (!shading.ShadowLights.empty())
        {
          // Headlight and shadow-casting lights, weighted by intensity; a
          // light counts only where its shadow ray escapes.
          double lit = shading.HeadlightIntensity * lambert, total = shading.HeadlightIntensity;
          const Eigen::Vector3d start = point + 1e-3 * shading.ShadowStart * n;
          for (std::size_t l = 0; l < shading.ShadowLights.size(); ++l)
          {
            const Eigen::Vector3d toLight(shading.ShadowLights[l].data());
            const double w = shading.ShadowLightIntensities[l];
            total += w;
            const double cosine = n.dot(toLight);
            if (cosine <= 0.0)
            {
              continue; // facing away: dark without a shadow ray
            }
            ++mine.ShadowRays;
            if (!caster.Occluded(start.data(), toLight.data(), shading.ShadowStart, shading.ShadowReach, mine))
            {
              lit += w * cosine;
            }
          }
          lambert = total > 0.0 ? lit / total : 0.0;
        }
        double intensity = std::min(1.0, shading.Ambient + shading.Diffuse * lambert);
        if (shading.AmbientOcclusionSamples > 0)
        {
          // Occluded directions darken creases and the spaces between drops.
          const double epsilon = 1e-3 * shading.AmbientOcclusionDistance;
          intensity *= AmbientOcclusion(caster, point, n, shading, epsilon, std::uint64_t(p) + 1, mine);
        }
        image.Intensity[p] = float(intensity);
        for (int c = 0; c < image.AttributeComponents; ++c)
        {
          image.Attribute[std::size_t(image.AttributeComponents) * p + c] = hit.Attribute[c];
        }
        for (int c = 0; c < 3; ++c)
        {
          image.RGBA[4 * p + c] = std::uint8_t(std::lround(255.0 * std::clamp(shading.Color[c] * intensity, 0.0, 1.0)));
        }
        image.RGBA[4 * p + 3] = 255;
      }
    }
  });
  for (const RayCounters& c : counters)
  {
    image.Counters += c;
  }
  return image;
}

} // namespace raysuite
