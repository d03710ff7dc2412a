// SPDX-License-Identifier: BSD-3-Clause
// The Embree ray caster against analytic surfaces and brute-force marching
// of phi over every kernel.
#include "FluidBlock.h"
#include "FluidSurfaceRayCaster.h"
#include "ParticleNeighborhoods.h"
#include "SmootherstepKernel.h"
#include "SurfaceImageRenderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

using namespace raysuite::fluid;

namespace
{
// Radius (in units of a) where a lone kernel c P(r / a) with c = 1 is 0.2.
double LoneKernelRadius()
{
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200; ++i)
  {
    const double m = 0.5 * (lo + hi);
    (ReversedSmootherstep(m) > 0.2 ? lo : hi) = m;
  }
  return 0.5 * (lo + hi);
}

SurfaceKernels OneSphere(double cx, double a)
{
  SurfaceKernels k;
  k.Center = { cx, 0.0, 0.0 };
  k.G = { 1 / a, 0, 0, 0, 1 / a, 0, 0, 0, 1 / a };
  k.Coefficient = { 1.0 };
  k.Extent = { a, a, a };
  k.AverageH = a;
  return k;
}

// Kernels of a 12^3 jittered block of fluid, preprocessed by the core.
SurfaceKernels Block(double shift = 0.0)
{
  return raysuite::fluid::testing::FluidBlock(12, shift);
}

SurfaceSettings Converged()
{
  SurfaceSettings s;
  s.SamplingStep = 0.0125;
  s.BisectionSteps = 16;
  return s;
}

// First crossing of phi = 0.2 by brute force: a fine march over phi of every
// kernel, then plain bisection.
double BruteForceHit(
  const FluidSurfaceRayCaster& c, const double o[3], const double d[3], double step, double tMax)
{
  auto f = [&](double t)
  {
    const double x[3] = { o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2] };
    return c.FieldBruteForce(x) - 0.2;
  };
  const bool inside = f(0.0) >= 0.0;
  for (double t = 0.0; t < tMax; t += step)
  {
    if ((f(t + step) >= 0.0) != inside)
    {
      double a = t, b = t + step;
      for (int i = 0; i < 60; ++i)
      {
        const double m = 0.5 * (a + b);
        ((f(m) >= 0.0) == inside ? a : b) = m;
      }
      return 0.5 * (a + b);
    }
  }
  return std::numeric_limits<double>::infinity();
}
} // namespace

TEST(FluidSurfaceRayCaster, LoneKernelHitsTheAnalyticSphere)
{
  const double a = 0.3, r = LoneKernelRadius() * a;
  for (const bool culling : { true, false })
  {
    FluidSurfaceRayCaster caster;
    SurfaceSettings s = Converged();
    s.OffsetCulling = culling;
    caster.Build(OneSphere(5.0, a), s);
    const double o[3] = { 0.0, 0.0, 0.0 }, d[3] = { 1.0, 0.0, 0.0 };
    RayCounters counters;
    const SurfaceHit hit = caster.Trace(o, d, 0.0, 100.0, counters);
    ASSERT_TRUE(hit.Hit);
    // Converged up to the candidates' float data: a few float steps of the
    // distance along the ray (2.4e-6 here, 1e-5 of the kernel's radius).
    EXPECT_NEAR(hit.T, 5.0 - r, 4.0 * 5.0 * std::numeric_limits<float>::epsilon());
    EXPECT_NEAR(hit.Normal[0], -1.0, 1e-9); // outward, towards the camera
    EXPECT_EQ(counters.FirstPassHits, culling ? 1u : 0u);
  }
  // Default accuracy: a 0.1 h step and 6 bisection steps land within 1e-4 h.
  FluidSurfaceRayCaster caster;
  caster.Build(OneSphere(5.0, a));
  const double o[3] = { 0.0, 0.0, 0.0 }, d[3] = { 1.0, 0.0, 0.0 };
  RayCounters counters;
  EXPECT_NEAR(caster.Trace(o, d, 0.0, 100.0, counters).T, 5.0 - r, 1e-4 * a);
}

TEST(FluidSurfaceRayCaster, RayMissingEveryBoundCostsNothing)
{
  FluidSurfaceRayCaster caster;
  caster.Build(OneSphere(5.0, 0.3));
  const double o[3] = { 0.0, 1.0, 0.0 }, d[3] = { 1.0, 0.0, 0.0 };
  RayCounters counters;
  EXPECT_FALSE(caster.Trace(o, d, 0.0, 100.0, counters).Hit);
  EXPECT_EQ(counters.KernelEvaluations, 0u);
  EXPECT_EQ(counters.Samples, 0u);
  EXPECT_EQ(counters.PrimaryRays, 1u);
}

TEST(FluidSurfaceRayCaster, MatchesBruteForceOnAFluidBlock)
{
  const SurfaceKernels kernels = Block();
  FluidSurfaceRayCaster caster;
  caster.Build(kernels, Converged());
  RayCounters counters;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.05, 0.27);
  int hits = 0;
  for (int r = 0; r < 60; ++r)
  {
    // Rays from a camera in front of the block, towards random targets.
    const double o[3] = { -0.6, 0.11, 0.5 };
    double d[3] = { 0.11 + u(rng) - o[0], u(rng) - o[1], u(rng) - o[2] };
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (double& c : d)
      c /= len;
    const SurfaceHit hit = caster.Trace(o, d, 0.0, 10.0, counters);
    const double expected = BruteForceHit(caster, o, d, 0.0005, 2.0);
    ASSERT_EQ(hit.Hit, std::isfinite(expected)) << "ray " << r;
    if (hit.Hit)
    {
      ++hits;
      EXPECT_NEAR(hit.T, expected, 1e-6) << "ray " << r;
      EXPECT_TRUE(std::isfinite(hit.Normal[0]) && std::isfinite(hit.Normal[1]) &&
        std::isfinite(hit.Normal[2]));
    }
  }
  EXPECT_GT(hits, 20);
  EXPECT_GT(counters.FirstPassHits, 0u);
}

TEST(FluidSurfaceRayCaster, OffsetCullingChangesWorkNotResults)
{
  const SurfaceKernels kernels = Block();
  FluidSurfaceRayCaster culled, full;
  SurfaceSettings s = Converged();
  culled.Build(kernels, s);
  s.OffsetCulling = false;
  full.Build(kernels, s);
  RayCounters cc, fc;
  for (int r = 0; r < 40; ++r)
  {
    const double o[3] = { -0.6, 0.01 * r, 0.12 }, d[3] = { 1.0, 0.0, 0.0 };
    const SurfaceHit a = culled.Trace(o, d, 0.0, 10.0, cc), b = full.Trace(o, d, 0.0, 10.0, fc);
    ASSERT_EQ(a.Hit, b.Hit);
    if (a.Hit)
    {
      EXPECT_NEAR(a.T, b.T, 1e-9);
    }
  }
  EXPECT_LT(cc.KernelCandidates, fc.KernelCandidates); // culling gathers fewer
}

// The full traversal in segments (the default) must find what one gather of
// the whole ray finds: rays through two blocks with a gap between them, from
// outside and from inside, also segments shorter than a kernel.
TEST(FluidSurfaceRayCaster, SegmentedTraversalFindsWhatTheWholeRayFinds)
{
  SurfaceKernels kernels = Block(0.0);
  SurfaceKernels far = Block(0.6); // and 0.2 higher: part of it behind nothing
  for (std::size_t i = 1; i < far.Center.size(); i += 3)
  {
    far.Center[i] += 0.2;
  }
  for (std::size_t i = 1; i < far.SphereCenter.size(); i += 3)
  {
    far.SphereCenter[i] += 0.2;
  }
  raysuite::fluid::testing::AppendKernels(kernels, far);
  for (const bool culling : { false, true })
  {
    SurfaceSettings s = Converged();
    s.OffsetCulling = culling;
    s.TraversalSegment = 0.0;
    FluidSurfaceRayCaster whole;
    whole.Build(kernels, s);
    for (const double segment : { 0.3, 4.0 })
    {
      s.TraversalSegment = segment;
      FluidSurfaceRayCaster segmented;
      segmented.Build(kernels, s);
      RayCounters counters;
      int hits = 0, behindTheGap = 0;
      for (int r = 0; r < 60; ++r)
      {
        // Some rays pass beside the near block and meet only the far one.
        const double o[3] = { -0.6, -0.05 + 0.0085 * r, 0.12 }, d[3] = { 1.0, 0.0, 0.02 * (r % 3) };
        const double n = std::sqrt(1.0 + d[2] * d[2]);
        const double u[3] = { d[0] / n, d[1] / n, d[2] / n };
        for (const bool outside : { true, false })
        {
          const double* start = outside ? o : kernels.SphereCenter.data(); // an inner sphere
          const SurfaceHit a = whole.Trace(start, u, 0.0, 10.0, counters, outside);
          const SurfaceHit b = segmented.Trace(start, u, 0.0, 10.0, counters, outside);
          ASSERT_EQ(a.Hit, b.Hit) << r << " " << segment << " " << culling << " " << outside;
          if (a.Hit)
          {
            EXPECT_NEAR(a.T, b.T, 1e-6) << r << " " << segment;
            hits += outside;
            behindTheGap += outside && a.T > 0.6 + 0.6 - 0.05;
          }
        }
      }
      EXPECT_GT(hits, 20);
      EXPECT_GT(behindTheGap, 0); // the gap was crossed
    }
  }
}

TEST(FluidSurfaceRayCaster, TranslationByAMillionRendersTheSame)
{
  FluidSurfaceRayCaster near, far;
  near.Build(Block(0.0), Converged());
  far.Build(Block(1e6), Converged());
  RayCounters counters;
  for (int r = 0; r < 20; ++r)
  {
    const double d[3] = { 1.0, 0.0, 0.0 };
    const double o[3] = { -0.6, 0.012 * r, 0.1 }, o2[3] = { 1e6 - 0.6, 0.012 * r, 0.1 };
    const SurfaceHit a = near.Trace(o, d, 0.0, 10.0, counters),
                     b = far.Trace(o2, d, 0.0, 10.0, counters);
    ASSERT_EQ(a.Hit, b.Hit) << r;
    if (a.Hit)
    {
      EXPECT_NEAR(a.T, b.T, 1e-6) << r; // the jitter shifts by less than 1e-10 in double
    }
  }
}

TEST(FluidSurfaceRayCaster, CameraInsideTheFluidSeesTheExit)
{
  // Deep inside, only inner spheres cover the fluid (phi is 0 there): the
  // surface seen is where the ray leaves the fluid on the far face.
  const SurfaceKernels kernels = Block();
  FluidSurfaceRayCaster caster;
  caster.Build(kernels, Converged());
  const double o[3] = { 0.11, 0.11, 0.11 }, d[3] = { 1.0, 0.0, 0.0 };
  auto inside = [&](double t)
  {
    const double x[3] = { o[0] + t, o[1], o[2] };
    for (std::size_t i = 0; i < kernels.GetNumberOfSpheres(); ++i)
    {
      const double* c = &kernels.SphereCenter[3 * i];
      const double r = kernels.SphereRadius[i];
      if ((x[0] - c[0]) * (x[0] - c[0]) + (x[1] - c[1]) * (x[1] - c[1]) +
          (x[2] - c[2]) * (x[2] - c[2]) <=
        r * r)
        return true;
    }
    return caster.FieldBruteForce(x) >= 0.2;
  };
  ASSERT_TRUE(inside(0.0));
  double a = 0.0, b = 1.0;
  for (double t = 0.0; t < 1.0; t += 0.0005)
  {
    if (!inside(t + 0.0005))
    {
      a = t;
      b = t + 0.0005;
      break;
    }
  }
  for (int i = 0; i < 60; ++i)
  {
    const double m = 0.5 * (a + b);
    (inside(m) ? a : b) = m;
  }
  RayCounters counters;
  const SurfaceHit hit = caster.Trace(o, d, 0.0, 10.0, counters, false);
  ASSERT_TRUE(hit.Hit);
  EXPECT_NEAR(hit.T, 0.5 * (a + b), 1e-6);
  EXPECT_GT(hit.T, 0.08);        // the far face, not the inner side of the shell
  EXPECT_GT(hit.Normal[0], 0.5); // outward at the far face
  EXPECT_EQ(counters.FirstPassHits, 0u);
}

TEST(FluidSurfaceRayCaster, ContainsIsTheFieldTestedByBruteForce)
{
  // Points over the block and around it against phi >= threshold or an
  // inner sphere, summed over every kernel and sphere; within a hair of
  // the surface either answer is right.
  const SurfaceKernels kernels = Block();
  FluidSurfaceRayCaster caster;
  caster.Build(kernels, Converged());
  auto inside = [&](const double x[3], bool& nearSurface)
  {
    const double phi = caster.FieldBruteForce(x);
    nearSurface = std::abs(phi - 0.2) < 0.02;
    for (std::size_t i = 0; i < kernels.GetNumberOfSpheres(); ++i)
    {
      const double* c = &kernels.SphereCenter[3 * i];
      const double r = kernels.SphereRadius[i];
      if ((x[0] - c[0]) * (x[0] - c[0]) + (x[1] - c[1]) * (x[1] - c[1]) +
          (x[2] - c[2]) * (x[2] - c[2]) <=
        r * r)
      {
        return true;
      }
    }
    return phi >= 0.2;
  };
  std::mt19937 random(5);
  std::uniform_real_distribution<double> u(-0.04, 0.26);
  int in = 0, out = 0, checked = 0;
  for (int i = 0; i < 400; ++i)
  {
    const double x[3] = { u(random), u(random), u(random) };
    bool nearSurface = false;
    const bool expected = inside(x, nearSurface);
    if (nearSurface)
    {
      continue;
    }
    ++checked;
    EXPECT_EQ(caster.Contains(x), expected) << x[0] << " " << x[1] << " " << x[2];
    (expected ? in : out) += 1;
  }
  EXPECT_GT(in, 100);
  EXPECT_GT(out, 100);
  EXPECT_GT(checked, 300);
  FluidSurfaceRayCaster empty;
  empty.Build(SurfaceKernels());
  const double origin[3] = { 0.0, 0.0, 0.0 };
  EXPECT_FALSE(empty.Contains(origin));
}

TEST(FluidSurfaceRayCaster, GrazingRaysStayFinite)
{
  const double a = 0.3;
  FluidSurfaceRayCaster caster;
  caster.Build(OneSphere(0.0, a), Converged());
  const double r = LoneKernelRadius() * a;
  RayCounters counters;
  for (const double y : { a, a * (1 - 1e-12), r, r * (1 - 1e-9), r * (1 + 1e-9) })
  {
    const double o[3] = { -5.0, y, 0.0 }, d[3] = { 1.0, 0.0, 0.0 };
    const SurfaceHit hit = caster.Trace(o, d, 0.0, 10.0, counters);
    EXPECT_TRUE(std::isfinite(hit.Normal[0]) && std::isfinite(hit.Normal[1]));
    if (hit.Hit)
    {
      EXPECT_TRUE(std::isfinite(hit.T));
      EXPECT_LE(y, r * (1 + 1e-6));
    }
  }
}

TEST(SurfaceImageRenderer, OrthographicImageOfALoneKernel)
{
  FluidSurfaceRayCaster caster;
  caster.Build(OneSphere(0.0, 0.5), Converged());
  // x, y in [-1, 1]; looking down -z from z = 10 (near) to z = -10 (far).
  const double worldToNdc[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -0.1, 0, 0, 0, 0, 1 };
  const int n = 64;
  const SurfaceImage image =
    SurfaceImageRenderer::Render(caster, worldToNdc, n, n, SurfaceShading());
  const double r = LoneKernelRadius() * 0.5;
  int covered = 0;
  for (int p = 0; p < n * n; ++p)
  {
    covered += image.RGBA[4 * p + 3] == 255;
    ASSERT_TRUE(std::isfinite(image.Depth[p]));
  }
  EXPECT_NEAR(double(covered) / (n * n), M_PI * r * r / 4.0, 0.02);
  // Pixel (32, 32) looks at (1/64, 1/64): the surface is at z = sqrt(r^2 - 2/64^2).
  const double z = std::sqrt(r * r - 2.0 / (64.0 * 64.0));
  EXPECT_NEAR(image.Depth[32 * n + 32], 0.5 * (-z / 10.0) + 0.5, 1e-6);
  EXPECT_EQ(image.Depth[0], 1.0f); // the corners see nothing
  EXPECT_EQ(image.Counters.PrimaryRays, std::uint64_t(n * n));
}

TEST(SurfaceImageRenderer, AmbientOcclusionOnlyWhenAskedAndOnlyWhereOccluded)
{
  const double worldToNdc[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -0.1, 0, 0, 0, 0, 1 };
  // A lone convex kernel: nothing occludes it, AO must not change a pixel.
  FluidSurfaceRayCaster lone;
  lone.Build(OneSphere(0.0, 0.5), Converged());
  SurfaceShading plain, ao;
  ao.AmbientOcclusionSamples = 8;
  ao.AmbientOcclusionDistance = 0.5;
  const SurfaceImage a = SurfaceImageRenderer::Render(lone, worldToNdc, 32, 32, plain);
  const SurfaceImage b = SurfaceImageRenderer::Render(lone, worldToNdc, 32, 32, ao);
  EXPECT_EQ(a.Counters.AmbientOcclusionRays, 0u);
  std::uint64_t hits = 0;
  for (std::size_t p = 0; p < a.Depth.size(); ++p)
  {
    hits += a.RGBA[4 * p + 3] == 255;
  }
  EXPECT_EQ(b.Counters.AmbientOcclusionRays, 8 * hits);
  EXPECT_EQ(a.RGBA, b.RGBA);
  // A block of fluid seen edge-on next to a second block: AO darkens the gap.
  SurfaceKernels two = Block(0.0), other = Block(0.27);
  for (std::size_t i = 0; i < other.GetNumberOfKernels(); ++i)
  {
    two.Center.insert(two.Center.end(), &other.Center[3 * i], &other.Center[3 * i] + 3);
    two.G.insert(two.G.end(), &other.G[9 * i], &other.G[9 * i] + 9);
    two.Extent.insert(two.Extent.end(), &other.Extent[3 * i], &other.Extent[3 * i] + 3);
    two.Coefficient.push_back(other.Coefficient[i]);
  }
  FluidSurfaceRayCaster pair;
  pair.Build(two);
  // Looking down -z on the top faces of both blocks (z = 0.22 .. 0.25).
  const double top[16] = { 4, 0, 0, -1.1, 0, 4, 0, -0.44, 0, 0, -0.1, 0, 0, 0, 0, 1 };
  ao.AmbientOcclusionDistance = 0.2;
  const SurfaceImage c = SurfaceImageRenderer::Render(pair, top, 64, 64, plain);
  const SurfaceImage d = SurfaceImageRenderer::Render(pair, top, 64, 64, ao);
  double darker = 0.0;
  for (std::size_t p = 0; p < c.Depth.size(); ++p)
  {
    darker += double(c.RGBA[4 * p + 2]) - double(d.RGBA[4 * p + 2]);
    ASSERT_GE(int(c.RGBA[4 * p + 2]), int(d.RGBA[4 * p + 2]) - 1); // AO never brightens
  }
  EXPECT_GT(darker, 0.0);
}

TEST(SurfaceImageRenderer, PointLightShadowsEndAtTheLight)
{
  // Looking down -z at a lone kernel at the origin; a second one at x = 2.5,
  // out of view, lies between it and a point light at x = 5 (shadowing its
  // +x side), or beyond a point light at x = 1.5 (no shadow: the shadow ray
  // ends at the light; a directional light along +x would be blocked).
  const double worldToNdc[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -0.1, 0, 0, 0, 0, 1 };
  auto scene = [](bool occluder)
  {
    SurfaceKernels k = OneSphere(0.0, 0.5);
    if (occluder)
    {
      const SurfaceKernels b = OneSphere(2.5, 0.5);
      k.Center.insert(k.Center.end(), b.Center.begin(), b.Center.end());
      k.G.insert(k.G.end(), b.G.begin(), b.G.end());
      k.Extent.insert(k.Extent.end(), b.Extent.begin(), b.Extent.end());
      k.Coefficient.push_back(1.0);
    }
    return k;
  };
  FluidSurfaceRayCaster alone, pair;
  alone.Build(scene(false), Converged());
  pair.Build(scene(true), Converged());
  auto lit = [&](const FluidSurfaceRayCaster& caster, double lightX, bool directional)
  {
    SurfaceShading s;
    s.ShadowStart = 0.05;
    s.ShadowReach = 100.0;
    s.HeadlightIntensity = 0.0;
    if (directional)
    {
      s.ShadowLights = { { 1.0, 0.0, 0.0 } };
      s.ShadowLightIntensities = { 1.0 };
    }
    else
    {
      s.PointLights = { { lightX, 0.0, 0.0 } };
      s.PointLightIntensities = { 1.0 };
    }
    const SurfaceImage image = SurfaceImageRenderer::Render(caster, worldToNdc, 48, 48, s);
    double sum = 0.0;
    for (std::size_t p = 0; p < image.Depth.size(); ++p)
    {
      sum += image.RGBA[4 * p + 2];
    }
    EXPECT_GT(image.Counters.ShadowRays, 0u);
    return sum;
  };
  EXPECT_LT(lit(pair, 5.0, false), 0.9 * lit(alone, 5.0, false)); // in the occluder's shadow
  EXPECT_EQ(lit(pair, 1.5, false), lit(alone, 1.5, false));       // occluder behind the light
  EXPECT_LT(lit(pair, 0.0, true), 0.9 * lit(alone, 0.0, true));   // a directional light is blocked
  // No light that casts shadows: no shadow rays.
  const SurfaceImage none =
    SurfaceImageRenderer::Render(pair, worldToNdc, 48, 48, SurfaceShading());
  EXPECT_EQ(none.Counters.ShadowRays, 0u);
}
