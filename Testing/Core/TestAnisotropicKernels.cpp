// SPDX-License-Identifier: BSD-3-Clause
// The kernel preprocessing on the hard cases of the FluidSurface issue:
// isolated, sheets, lines, coincident points, isotropic neighbourhoods,
// far translations and extreme scales, NaN input, 0-2 particles.
#include "AnisotropicKernels.h"
#include "ParticleNeighborhoods.h"
#include "SmootherstepKernel.h"
#include "UnionFind.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

using namespace raysuite::fluid;

namespace
{
struct Particles
{
  std::vector<double> XYZ, H, V;
  std::vector<BoundaryKind> Kinds;
  std::size_t Size() const { return H.size(); }
  void Add(double x, double y, double z, double h, BoundaryKind k = BoundaryKind::Inner)
  {
    XYZ.insert(XYZ.end(), { x, y, z });
    H.push_back(h);
    V.insert(V.end(), { 0.0, 0.0, 0.0 });
    Kinds.push_back(k);
  }
  // Kinds from neighbour counts, as the Particle Neighborhoods filter does.
  void Classify()
  {
    HashGrid<double> grid;
    grid.Build(XYZ.data(), Size(), H[0]);
    const auto counts = ParticleNeighborhoods::CountNeighbors(grid, Size(), H.data());
    const NeighborhoodSettings settings;
    const RankReduction single;
    Kinds = ParticleNeighborhoods::Classify(
      counts, ParticleNeighborhoods::ReferenceNeighborCount(counts, settings, single), settings);
  }
  KernelOutput Run(const KernelSettings& s = KernelSettings()) const
  {
    KernelInput in;
    in.Count = Size();
    in.XYZ = XYZ.data();
    in.H = H.data();
    in.Velocity = V.data();
    in.Kinds = Kinds.data();
    return AnisotropicKernels::Compute(in, s);
  }
};

Particles Block(
  int nx, int ny, int nz, double s, double hFactor, double jitter = 0.0, unsigned seed = 1)
{
  Particles p;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter * s, jitter * s);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        p.Add(i * s + u(rng), j * s + u(rng), k * s + u(rng), hFactor * s);
  p.Classify();
  return p;
}

// No NaN or Inf may reach G, rho, the coefficient or any other output.
void ExpectAllFinite(const KernelOutput& o)
{
  for (const auto* v : { &o.Smoothed, &o.G, &o.Stretch, &o.Rotation, &o.Extent, &o.Density,
         &o.Coefficient, &o.InnerRadius })
  {
    for (const double x : *v)
    {
      ASSERT_TRUE(std::isfinite(x));
    }
  }
  for (std::size_t i = 0; i < o.Role.size(); ++i)
  {
    if (o.Role[i] == KernelRole::Kernel)
    {
      ASSERT_GT(o.Density[i], 0.0);
      ASSERT_GT(o.Coefficient[i], 0.0);
      ASSERT_GT(o.Stretch[3 * i + 2], 0.0);
    }
  }
}

double Semi(const KernelOutput& o, std::size_t i, int k)
{
  return o.Stretch[3 * i + k];
}
} // namespace

TEST(AnisotropicKernels, SingleIsolatedParticleAtRestIsASphere)
{
  Particles p;
  p.Add(1.0, 2.0, 3.0, 0.2, BoundaryKind::Isolated);
  const auto o = p.Run();
  ExpectAllFinite(o);
  ASSERT_EQ(o.Role[0], KernelRole::Kernel);
  EXPECT_EQ(o.IsolatedKernels, 1u);
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_NEAR(Semi(o, 0, k), 0.35 * 0.2, 1e-15);
    EXPECT_NEAR(o.Extent[k], 0.35 * 0.2, 1e-15);
  }
  EXPECT_NEAR(o.Coefficient[0], 1.0, 1e-12); // rho is the particle's own det(G)
}

TEST(AnisotropicKernels, IsolatedVelocityAlongMinusX)
{
  // The rotation of e_x onto -e_x is a half turn: it must not blow up.
  for (const double speed : { 1e-300, 0.01, 10.0, 1e300 })
  {
    Particles p;
    p.Add(0.0, 0.0, 0.0, 0.1, BoundaryKind::Isolated);
    p.V = { -speed, 0.0, 0.0 };
    const auto o = p.Run();
    ExpectAllFinite(o);
    const double vn = std::min(speed / 0.1, 50.0);
    const double ma = 1.0 + 0.3 * vn / 50.0;
    EXPECT_NEAR(Semi(o, 0, 0), 0.035 * ma, 1e-15);
    EXPECT_NEAR(Semi(o, 0, 1), 0.035 / std::sqrt(ma), 1e-15);
    EXPECT_NEAR(o.Extent[0], 0.035 * ma, 1e-15); // the long axis is along x
    EXPECT_NEAR(o.Extent[1], 0.035 / std::sqrt(ma), 1e-15);
    EXPECT_NEAR(o.G[0], 1.0 / (0.035 * ma), 1e-9); // G e_x = e_x / a_1
  }
}

TEST(AnisotropicKernels, LatticeBlockIsIsotropicInside)
{
  const double s = 0.02;
  const auto p = Block(16, 16, 16, s, 2.5);
  const auto o = p.Run();
  ExpectAllFinite(o);
  EXPECT_GT(o.Inner, 0u);
  EXPECT_GT(o.Kernels, 0u);
  EXPECT_EQ(o.Components, 1u);
  EXPECT_EQ(o.Skipped, 0u);
  EXPECT_FALSE(o.Scaling.UsedFallback());
  EXPECT_EQ(o.Scaling.GetDegree(), 0); // one h: a constant fit
  const double h = 2.5 * s;
  for (std::size_t i = 0; i < p.Size(); ++i)
  {
    if (o.Role[i] == KernelRole::InnerSphere)
    {
      EXPECT_DOUBLE_EQ(o.InnerRadius[i], 0.5 * h);
    }
  }
  // The fitted k_s normalises a full neighbourhood's covariance to volume 1.
  EXPECT_NEAR(o.Scaling.Evaluate(h) * h * h, KernelScalingFit::ContinuumScaling, 0.15 * 6.67);
}

TEST(AnisotropicKernels, IsotropicNeighbourhoodGivesASphere)
{
  // Everything thick boundary: the centre of a cubic lattice sees equal
  // eigenvalues (any eigenvectors); G must come out as a multiple of I.
  auto p = Block(11, 11, 11, 0.02, 2.5);
  for (auto& k : p.Kinds)
  {
    k = BoundaryKind::Boundary;
  }
  const auto o = p.Run();
  ExpectAllFinite(o);
  const std::size_t centre = 5 + 11 * (5 + 11 * 5);
  ASSERT_EQ(o.Role[centre], KernelRole::Kernel);
  EXPECT_NEAR(Semi(o, centre, 0) / Semi(o, centre, 2), 1.0, 1e-9);
  const double* g = &o.G[9 * centre];
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      EXPECT_NEAR(g[3 * r + c], r == c ? g[0] : 0.0, 1e-9 * g[0]);
    }
  }
  const double h = 0.05; // continuum k_s (no inner particles): volume near h^3
  EXPECT_NEAR(Semi(o, centre, 0) * Semi(o, centre, 1) * Semi(o, centre, 2) / (h * h * h), 1.0, 0.3);
}

TEST(AnisotropicKernels, DensityMatchesBruteForce)
{
  const auto p = Block(10, 10, 10, 0.02, 2.5, 0.2);
  const auto o = p.Run();
  ExpectAllFinite(o);
  for (std::size_t i = 0; i < p.Size(); i += 37)
  {
    if (o.Role[i] != KernelRole::Kernel)
    {
      continue;
    }
    double rho = 0.0;
    for (std::size_t j = 0; j < p.Size(); ++j)
    {
      if (o.Role[j] != KernelRole::Kernel)
      {
        continue;
      }
      double r[3], gr2 = 0.0;
      for (int a = 0; a < 3; ++a)
      {
        r[a] = o.Smoothed[3 * i + a] - o.Smoothed[3 * j + a];
      }
      for (int a = 0; a < 3; ++a)
      {
        const double ga =
          o.G[9 * j + 3 * a] * r[0] + o.G[9 * j + 3 * a + 1] * r[1] + o.G[9 * j + 3 * a + 2] * r[2];
        gr2 += ga * ga;
      }
      const double detG = 1.0 / (o.Stretch[3 * j] * o.Stretch[3 * j + 1] * o.Stretch[3 * j + 2]);
      rho += detG * ReversedSmootherstep(std::sqrt(gr2));
    }
    EXPECT_NEAR(o.Density[i], rho, 1e-9 * rho) << "particle " << i;
  }
}

TEST(AnisotropicKernels, SheetIsClampedToTheAnisotropyRatio)
{
  // One particle thick (all of it free surface): rank-2 covariance; the
  // thin axis is clamped to 1/k_r.
  auto p = Block(30, 30, 1, 0.02, 3.0);
  for (auto& k : p.Kinds)
  {
    k = BoundaryKind::Boundary;
  }
  const auto o = p.Run();
  ExpectAllFinite(o);
  EXPECT_EQ(o.Inner, 0u);
  EXPECT_TRUE(o.Scaling.UsedFallback()); // no inner particle to fit k_s on
  const std::size_t centre = 15 + 30 * 15;
  ASSERT_EQ(o.Role[centre], KernelRole::Kernel);
  EXPECT_NEAR(Semi(o, centre, 0) / Semi(o, centre, 2), 4.0, 1e-9);
  EXPECT_NEAR(Semi(o, centre, 0) / Semi(o, centre, 1), 1.0, 0.05);
}

TEST(AnisotropicKernels, LineIsClampedOnBothMinorAxes)
{
  Particles p;
  for (int i = 0; i < 200; ++i)
  {
    p.Add(0.01 * i, 0.0, 0.0, 0.12, BoundaryKind::Boundary);
  }
  const auto o = p.Run();
  ExpectAllFinite(o);
  EXPECT_EQ(o.IsolatedKernels, 18u); // 9 at each end have fewer than 20 neighbours
  EXPECT_NEAR(Semi(o, 100, 0) / Semi(o, 100, 1), 4.0, 1e-9);
  EXPECT_NEAR(Semi(o, 100, 0) / Semi(o, 100, 2), 4.0, 1e-9);
  EXPECT_GT(o.Extent[300], o.Extent[301]); // long along x
}

TEST(AnisotropicKernels, CoincidentParticlesFallBackToSpheres)
{
  Particles p;
  for (int i = 0; i < 50; ++i)
  {
    p.Add(0.5, 0.5, 0.5, 1.0, BoundaryKind::Boundary);
  }
  const auto o = p.Run();
  ExpectAllFinite(o);
  EXPECT_EQ(o.IsolatedKernels, 50u);
  EXPECT_NEAR(o.Coefficient[0], 1.0 / 50.0, 1e-12);
}

TEST(AnisotropicKernels, TranslationByAMillionKeepsTheKernels)
{
  auto p = Block(12, 12, 12, 0.02, 2.5, 0.2);
  const auto reference = p.Run();
  for (std::size_t i = 0; i < p.XYZ.size(); ++i)
  {
    p.XYZ[i] += 1e6;
  }
  const auto moved = p.Run();
  ExpectAllFinite(moved);
  ASSERT_EQ(moved.Kernels, reference.Kernels);
  for (std::size_t i = 0; i < reference.G.size(); ++i)
  {
    EXPECT_NEAR(moved.G[i], reference.G[i], 1e-5 * std::abs(reference.G[0]) + 1e-6);
  }
  for (std::size_t i = 0; i < reference.Coefficient.size(); ++i)
  {
    EXPECT_NEAR(moved.Coefficient[i], reference.Coefficient[i], 1e-6);
  }
}

TEST(AnisotropicKernels, ScaleInvariance)
{
  const auto p = Block(10, 10, 10, 0.02, 2.5, 0.2);
  const auto reference = p.Run();
  for (const double scale : { 1e-4, 1e4 })
  {
    auto q = p;
    for (auto& x : q.XYZ)
      x *= scale;
    for (auto& h : q.H)
      h *= scale;
    const auto o = q.Run();
    ExpectAllFinite(o);
    ASSERT_EQ(o.Kernels, reference.Kernels);
    for (std::size_t i = 0; i < o.G.size(); ++i)
    {
      EXPECT_NEAR(o.G[i] * scale, reference.G[i], 1e-7 * std::abs(reference.G[i]) + 1e-7);
    }
    for (std::size_t i = 0; i < o.Coefficient.size(); ++i)
    {
      EXPECT_NEAR(o.Coefficient[i], reference.Coefficient[i], 1e-9);
    }
  }
}

TEST(AnisotropicKernels, NonFiniteParticlesAreSkippedAndChangeNothing)
{
  auto p = Block(8, 8, 8, 0.02, 2.5, 0.2);
  const auto reference = p.Run();
  auto q = p;
  q.Add(std::nan(""), 0.0, 0.0, 0.05);
  q.Add(0.0, 0.0, 0.0, std::numeric_limits<double>::infinity());
  q.Add(0.05, 0.05, 0.05, 0.05);
  q.V[3 * (q.Size() - 1)] = std::nan("");
  const auto o = q.Run();
  ExpectAllFinite(o);
  EXPECT_EQ(o.Skipped, 3u);
  for (std::size_t i = p.Size(); i < q.Size(); ++i)
  {
    EXPECT_EQ(o.Role[i], KernelRole::Skipped);
  }
  for (std::size_t i = 0; i < reference.G.size(); ++i)
  {
    EXPECT_EQ(o.G[i], reference.G[i]);
  }
}

TEST(AnisotropicKernels, EmptyOneAndTwoParticles)
{
  Particles none;
  EXPECT_EQ(none.Run().Role.size(), 0u);
  Particles one;
  one.Add(0, 0, 0, 0.1, BoundaryKind::Isolated);
  ExpectAllFinite(one.Run());
  Particles two = one;
  two.Add(0.01, 0, 0, 0.1, BoundaryKind::Isolated);
  const auto o = two.Run();
  ExpectAllFinite(o);
  EXPECT_EQ(o.Components, 1u); // 0.01 < 0.45 h: connected
  EXPECT_NEAR(o.Coefficient[0], o.Coefficient[1], 1e-12);
}

TEST(AnisotropicKernels, SeparateBlobsAreSeparateComponents)
{
  auto p = Block(6, 6, 6, 0.02, 2.5);
  auto q = Block(6, 6, 6, 0.02, 2.5);
  for (std::size_t i = 0; i < q.Size(); ++i)
  {
    p.Add(q.XYZ[3 * i] + 1.0, q.XYZ[3 * i + 1], q.XYZ[3 * i + 2], q.H[i], q.Kinds[i]);
  }
  const auto o = p.Run();
  ExpectAllFinite(o);
  EXPECT_EQ(o.Components, 2u);
  EXPECT_NE(o.Component[0], o.Component[p.Size() - 1]);
}

TEST(AnisotropicKernels, SmoothingMatchesBruteForce)
{
  const auto p = Block(8, 8, 8, 0.02, 2.5, 0.25, 5);
  const auto o = p.Run();
  for (std::size_t i = 0; i < p.Size(); ++i)
  {
    if (o.Role[i] != KernelRole::Kernel)
    {
      continue;
    }
    const double rs = 1.25 * p.H[i];
    double sw = 0.0, sum[3] = { 0, 0, 0 };
    int count = 0;
    for (std::size_t j = 0; j < p.Size(); ++j)
    {
      double d2 = 0;
      for (int a = 0; a < 3; ++a)
        d2 += (p.XYZ[3 * j + a] - p.XYZ[3 * i + a]) * (p.XYZ[3 * j + a] - p.XYZ[3 * i + a]);
      const double d = std::sqrt(d2);
      count += (j != i && d <= p.H[i]);
      const bool same = o.Role[j] != KernelRole::Kernel || o.Component[j] == o.Component[i];
      if (d < rs && same)
      {
        const double w = 1.0 - std::pow(d / rs, 3);
        sw += w;
        for (int a = 0; a < 3; ++a)
          sum[a] += w * (p.XYZ[3 * j + a] - p.XYZ[3 * i + a]);
      }
    }
    const double lambda = count < 20 ? 0.1 : 0.9;
    for (int a = 0; a < 3; ++a)
    {
      EXPECT_NEAR(o.Smoothed[3 * i + a], p.XYZ[3 * i + a] + lambda * sum[a] / sw, 1e-12);
    }
  }
}

// Ranks hand the core their particles in any order (thesis 3.5): every bit
// of the result must follow the particle, not its index.
TEST(AnisotropicKernels, ResultDoesNotDependOnInputOrder)
{
  auto p = Block(9, 7, 6, 0.02, 2.5, 0.25, 3);
  p.Add(0.5, 0.5, 0.5, 0.05, BoundaryKind::Isolated); // a splash drop
  p.V[p.V.size() - 3] = 1.0;
  const auto o = p.Run();
  std::vector<std::size_t> order(p.Size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::shuffle(order.begin(), order.end(), std::mt19937(11));
  Particles q;
  for (const std::size_t i : order)
  {
    q.Add(p.XYZ[3 * i], p.XYZ[3 * i + 1], p.XYZ[3 * i + 2], p.H[i], p.Kinds[i]);
    std::copy_n(&p.V[3 * i], 3, &q.V[q.V.size() - 3]);
  }
  const auto r = q.Run();
  ASSERT_EQ(o.Components, r.Components);
  ASSERT_EQ(o.Scaling.GetCoefficients(), r.Scaling.GetCoefficients());
  for (std::size_t k = 0; k < order.size(); ++k)
  {
    const std::size_t i = order[k];
    ASSERT_EQ(o.Role[i], r.Role[k]);
    ASSERT_EQ(o.Component[i], r.Component[k]);
    ASSERT_EQ(o.Density[i], r.Density[k]); // bit-identical
    for (int c = 0; c < 9; ++c)
    {
      ASSERT_EQ(o.G[9 * i + c], r.G[9 * k + c]);
    }
    for (int c = 0; c < 3; ++c)
    {
      ASSERT_EQ(o.Smoothed[3 * i + c], r.Smoothed[3 * k + c]);
    }
  }
}

TEST(KernelScalingFit, RecoversPolynomialAndFallsBack)
{
  std::vector<double> h, ks;
  for (int i = 0; i < 400; ++i)
  {
    const double hi = 0.01 + 0.01 * (i % 100) / 99.0; // h in [0.01, 0.02]
    const double t = 2.0 * (hi - 0.01) / 0.01 - 1.0;
    h.push_back(hi);
    ks.push_back((6.0 + 0.5 * t - 0.25 * t * t * t) / (hi * hi));
  }
  KernelScalingFit fit;
  fit.Fit(h, ks);
  EXPECT_EQ(fit.GetDegree(), 4);
  EXPECT_FALSE(fit.UsedFallback());
  for (const double hi : { 0.01, 0.0137, 0.02 })
  {
    const double t = 2.0 * (hi - 0.01) / 0.01 - 1.0;
    // Bucket means average t^3 over the bucket: a few 1e-4 of bias at most.
    EXPECT_NEAR(fit.Evaluate(hi) * hi * hi, 6.0 + 0.5 * t - 0.25 * t * t * t, 2e-3);
  }
  // Outside the sampled range the fit is clamped, not extrapolated.
  EXPECT_NEAR(fit.Evaluate(1.0) * 1.0, fit.Evaluate(0.02) * 0.02 * 0.02, 1e-9);
  KernelScalingFit empty;
  empty.Fit({}, {});
  EXPECT_TRUE(empty.UsedFallback());
  EXPECT_NEAR(empty.Evaluate(0.5), KernelScalingFit::ContinuumScaling / 0.25, 1e-12);
  KernelScalingFit junk;
  junk.Fit({ 0.1, -1.0, std::nan("") }, { 0.0, 5.0, 5.0 });
  EXPECT_TRUE(junk.UsedFallback());
}

TEST(UnionFind, LabelsInOrderOfSmallestElement)
{
  UnionFind sets(6);
  sets.Union(4, 2);
  sets.Union(5, 0);
  sets.Union(2, 3);
  EXPECT_EQ(sets.Labels(), (std::vector<std::int32_t>{ 0, 1, 2, 2, 2, 0 }));
}
