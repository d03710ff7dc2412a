// SPDX-License-Identifier: BSD-3-Clause
// A jittered block of fluid preprocessed by the FluidSurface core: the
// kernels the ray caster's tests and benchmarks render.
#pragma once

#include "AnisotropicKernels.h"
#include "HashGrid.h"
#include "ParticleNeighborhoods.h"
#include "SurfaceKernels.h"

#include <random>
#include <vector>

namespace raysuite::fluid::testing
{

/// side^3 particles 0.02 apart (jitter 0.2 spacing), h = 2.5 spacing,
/// starting at x = shift.
inline SurfaceKernels FluidBlock(int side = 12, double shift = 0.0)
{
  const double s = 0.02, h = 2.5 * s;
  std::vector<double> xyz, hs;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.2 * s, 0.2 * s);
  for (int k = 0; k < side; ++k)
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i)
      {
        xyz.insert(xyz.end(), { shift + i * s + u(rng), j * s + u(rng), k * s + u(rng) });
        hs.push_back(h);
      }
  const std::size_t n = hs.size();
  HashGrid<double> grid;
  grid.Build(xyz.data(), n, h);
  const auto counts = ParticleNeighborhoods::CountNeighbors(grid, n, hs.data());
  const NeighborhoodSettings ns;
  const RankReduction single;
  const auto kinds = ParticleNeighborhoods::Classify(
    counts, ParticleNeighborhoods::ReferenceNeighborCount(counts, ns, single), ns);
  KernelInput in;
  in.Count = n;
  in.XYZ = xyz.data();
  in.H = hs.data();
  in.Kinds = kinds.data();
  const KernelOutput o = AnisotropicKernels::Compute(in, KernelSettings());
  SurfaceKernels k;
  for (std::size_t i = 0; i < n; ++i)
  {
    if (o.Role[i] == KernelRole::Kernel)
    {
      k.Center.insert(k.Center.end(), &o.Smoothed[3 * i], &o.Smoothed[3 * i] + 3);
      k.G.insert(k.G.end(), &o.G[9 * i], &o.G[9 * i] + 9);
      k.Extent.insert(k.Extent.end(), &o.Extent[3 * i], &o.Extent[3 * i] + 3);
      k.Coefficient.push_back(o.Coefficient[i]);
    }
    else if (o.Role[i] == KernelRole::InnerSphere)
    {
      k.SphereCenter.insert(k.SphereCenter.end(), &xyz[3 * i], &xyz[3 * i] + 3);
      k.SphereRadius.push_back(o.InnerRadius[i]);
    }
  }
  k.AverageH = h;
  return k;
}

/// Appends from's kernels and spheres to to's (no attributes).
inline void AppendKernels(SurfaceKernels& to, const SurfaceKernels& from)
{
  auto append = [](std::vector<double>& a, const std::vector<double>& b)
  { a.insert(a.end(), b.begin(), b.end()); };
  append(to.Center, from.Center);
  append(to.G, from.G);
  append(to.Coefficient, from.Coefficient);
  append(to.Extent, from.Extent);
  append(to.SphereCenter, from.SphereCenter);
  append(to.SphereRadius, from.SphereRadius);
}

} // namespace raysuite::fluid::testing
