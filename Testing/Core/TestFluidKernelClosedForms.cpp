// SPDX-License-Identifier: BSD-3-Clause
// Fluid Surface against closed forms (issue 22): the kernel P against its
// factored form, the ray caster's hit points and normals on one isotropic
// and one anisotropic kernel against the closed-form level set (a sphere,
// an ellipsoid: ray-quadric intersection and the quadric's gradient), and
// the anisotropic matrix G of particles on a line and on a plane in general
// position, whose covariance eigenvectors are known. Each check has a wrong
// answer next to it that must fail the same tolerance.
#include "AnisotropicKernels.h"
#include "FluidSurfaceRayCaster.h"
#include "SmootherstepKernel.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

using namespace raysuite::fluid;

namespace
{
using Vec = std::array<double, 3>;
using Mat = std::array<double, 9>; // row-major

double Dot(const Vec& a, const Vec& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec Add(const Vec& a, const Vec& b, double s = 1.0)
{
  return { a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2] };
}
Vec Unit(const Vec& a)
{
  const double n = std::sqrt(Dot(a, a));
  return { a[0] / n, a[1] / n, a[2] / n };
}
Vec Mul(const Mat& m, const Vec& v)
{
  return { m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
    m[6] * v[0] + m[7] * v[1] + m[8] * v[2] };
}
Vec Cross(const Vec& a, const Vec& b)
{
  return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}
double AngleBetween(const Vec& a, const Vec& b)
{
  return std::atan2(std::sqrt(Dot(Cross(a, b), Cross(a, b))), Dot(a, b));
}

/// P in its factored form (1 - x)^3 (1 + 3x + 6x^2), the same polynomial
/// as 1 - (6x^5 - 15x^4 + 10x^3) written differently.
double FactoredP(double x)
{
  if (x >= 1)
    return 0;
  if (x <= 0)
    return 1;
  return (1 - x) * (1 - x) * (1 - x) * (1 + 3 * x + 6 * x * x);
}

/// The radius s (kernel units) where c P(s) = iso, by bisection on the
/// factored form (P decreases on [0, 1]).
double LevelRadius(double c, double iso)
{
  double lo = 0, hi = 1;
  for (int i = 0; i < 200; ++i)
  {
    const double m = 0.5 * (lo + hi);
    (c * FactoredP(m) > iso ? lo : hi) = m;
  }
  return 0.5 * (lo + hi);
}

/// G = R diag(1 / a) R^T, R's columns the axes.
Mat KernelMatrix(const Vec& e0, const Vec& e1, const Vec& e2, const Vec& a)
{
  const Vec e[3] = { e0, e1, e2 };
  Mat g{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k)
        g[3 * r + c] += e[k][r] * e[k][c] / a[k];
  return g;
}

SurfaceKernels OneKernel(
  const Vec& p, const Mat& g, const Vec& e0, const Vec& e1, const Vec& e2, const Vec& a, double c)
{
  SurfaceKernels k;
  k.Center = { p[0], p[1], p[2] };
  k.G.assign(g.begin(), g.end());
  k.Coefficient = { c };
  // The ellipsoid's box: half size sqrt(sum_k (a_k e_k)_axis^2).
  const Vec e[3] = { e0, e1, e2 };
  for (int axis = 0; axis < 3; ++axis)
  {
    double s = 0;
    for (int j = 0; j < 3; ++j)
      s += (a[j] * e[j][axis]) * (a[j] * e[j][axis]);
    k.Extent.push_back(std::sqrt(s));
  }
  k.AverageH = std::cbrt(a[0] * a[1] * a[2]);
  return k;
}

struct ClosedFormHit
{
  bool Hit;
  double T;
  Vec Normal;
};

/// Ray o + t d against the level set |G (x - p)| = s: the quadric
/// |G (o - p) + t G d|^2 = s^2, its first root; normal along the gradient
/// of |G (x - p)|^2, G^T G (x - p), outward.
ClosedFormHit QuadricHit(const Vec& o, const Vec& d, const Vec& p, const Mat& g, double s)
{
  const Vec u = Mul(g, Add(o, p, -1.0)), w = Mul(g, d);
  const double A = Dot(w, w), B = 2 * Dot(u, w), C = Dot(u, u) - s * s;
  const double disc = B * B - 4 * A * C;
  if (disc <= 0)
    return { false, 0, {} };
  const double t = (-B - std::sqrt(disc)) / (2 * A);
  const Vec x = Add(o, d, t);
  const Vec gu = Mul(g, Add(x, p, -1.0));
  return { true, t, Unit(Mul(g, gu)) }; // G symmetric: G^T G r = G (G r)
}

} // namespace

TEST(FluidKernelClosedForms, ReversedSmootherstepIsItsClosedForm)
{
  // Values on a fine grid of [0, 1] and beyond, in double and float.
  double worst = 0, worstFloat = 0, worstDerivative = 0;
  for (int i = -100; i <= 1100; ++i)
  {
    const double x = i / 1000.0;
    worst = std::max(worst, std::abs(ReversedSmootherstep(x) - FactoredP(x)));
    worstFloat = std::max(
      worstFloat, std::abs(double(ReversedSmootherstep(float(x))) - FactoredP(double(float(x)))));
    // The derivative against a central difference of the closed form
    // (exact up to h^2 P''' / 6 with P''' bounded by 60).
    const double h = 1e-5;
    const double fd = (FactoredP(x + h) - FactoredP(x - h)) / (2 * h);
    worstDerivative = std::max(worstDerivative, std::abs(ReversedSmootherstepDerivative(x) - fd));
  }
  std::printf("P: largest error %.3g (double), %.3g (float); dP/dx against differences %.3g\n",
    worst, worstFloat, worstDerivative);
  // Measured 1.6e-15, 8.8e-7 (float: a few ulps of the terms near 1) and
  // 9.9e-10 (the difference's own h^2 error); tolerances a few times that.
  EXPECT_LE(worst, 5e-15);
  EXPECT_LE(worstFloat, 3e-6);
  EXPECT_LE(worstDerivative, 4e-9);
  // The named points: P(0) = 1, P(1/2) = 1/2, P(1) = 0, zero beyond the
  // support, symmetric P(x) + P(1 - x) = 1.
  EXPECT_EQ(ReversedSmootherstep(0.0), 1.0);
  EXPECT_EQ(ReversedSmootherstep(0.5), 0.5);
  EXPECT_EQ(ReversedSmootherstep(1.0), 0.0);
  EXPECT_EQ(ReversedSmootherstep(1.0 + 1e-12), 0.0);
  EXPECT_EQ(ReversedSmootherstep(7.0), 0.0);
  EXPECT_EQ(ReversedSmootherstep(-0.5), 1.0);
  for (double x : { 0.1, 0.27, 0.5, 0.73, 0.9 })
    EXPECT_NEAR(ReversedSmootherstep(x) + ReversedSmootherstep(1 - x), 1.0, 1e-15) << x;
  // Support end and start: P, P' and P'' all go to 0 (C2): P'(x) = -30 x^2 (1 - x)^2,
  // P''(x) = -60 x (1 - x) (1 - 2x).
  for (double e : { 1e-3, 1e-4 })
  {
    EXPECT_NEAR(ReversedSmootherstep(1 - e), 10 * e * e * e, 20 * e * e * e * e)
      << "P ~ 10 (1 - x)^3 at the end";
    EXPECT_NEAR(ReversedSmootherstepDerivative(1 - e), -30 * e * e, 70 * e * e * e);
    EXPECT_NEAR(ReversedSmootherstepDerivative(e), -30 * e * e, 70 * e * e * e);
    const double second = (ReversedSmootherstepDerivative(1 - e + 1e-7) -
                            ReversedSmootherstepDerivative(1 - e - 1e-7)) /
      2e-7;
    EXPECT_NEAR(second, 60 * e, 200 * e * e);
  }
  EXPECT_EQ(ReversedSmootherstepDerivative(0.0), 0.0);
  EXPECT_EQ(ReversedSmootherstepDerivative(1.0), 0.0);
  EXPECT_EQ(ReversedSmootherstepDerivative(1.5), 0.0);
  EXPECT_NEAR(ReversedSmootherstepDerivative(0.5), -30.0 / 16.0, 1e-15);
  // Negative control: smoothstep's reverse 1 - (3x^2 - 2x^3), a kernel of
  // the same shape with the same ends and centre, fails the value check.
  double smoothstepError = 0;
  for (int i = 0; i <= 1000; ++i)
  {
    const double x = i / 1000.0;
    smoothstepError =
      std::max(smoothstepError, std::abs(1 - (3 * x * x - 2 * x * x * x) - FactoredP(x)));
  }
  EXPECT_GT(smoothstepError, 1e3 * 3e-6);
}

TEST(FluidKernelClosedForms, IsotropicKernelHitsAndNormalsAreTheSphere)
{
  const Vec p = { 0.3, -0.2, 0.5 };
  const double a = 0.4, c = 1.3, iso = 0.2;
  const Vec ex{ 1, 0, 0 }, ey{ 0, 1, 0 }, ez{ 0, 0, 1 };
  const Mat g = KernelMatrix(ex, ey, ez, { a, a, a });
  const double s = LevelRadius(c, iso); // kernel units; the sphere's radius is s a
  FluidSurfaceRayCaster caster;
  SurfaceSettings settings;
  settings.SamplingStep = 0.0125;
  settings.BisectionSteps = 16;
  caster.Build(OneKernel(p, g, ex, ey, ez, { a, a, a }, c), settings);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  double worstT = 0, worstAngle = 0;
  int hits = 0;
  for (int i = 0; i < 400; ++i)
  {
    // From a point 3 away, aimed at a random point of the sphere's disc
    // (impact parameter up to 0.95 of the radius: no grazing rays).
    const Vec from = Unit({ n(rng), n(rng), n(rng) });
    const Vec o = Add(p, from, 3.0);
    const Vec side = Unit(Cross(from, Vec{ n(rng), n(rng), n(rng) }));
    const Vec target = Add(p, side, 0.95 * s * a * std::sqrt(u(rng)));
    const Vec d = Unit(Add(target, o, -1.0));
    const ClosedFormHit expected = QuadricHit(o, d, p, g, s);
    ASSERT_TRUE(expected.Hit);
    RayCounters counters;
    const SurfaceHit hit = caster.Trace(o.data(), d.data(), 0.0, 10.0, counters);
    ASSERT_TRUE(hit.Hit) << i;
    ++hits;
    // The sphere: |x - p| = s a, normal (x - p) / |x - p|.
    const Vec x = Add(o, d, expected.T);
    EXPECT_NEAR(std::sqrt(Dot(Add(x, p, -1.0), Add(x, p, -1.0))), s * a, 1e-12);
    EXPECT_LT(AngleBetween(expected.Normal, Unit(Add(x, p, -1.0))), 1e-12);
    worstT = std::max(worstT, std::abs(hit.T - expected.T));
    worstAngle = std::max(
      worstAngle, AngleBetween({ hit.Normal[0], hit.Normal[1], hit.Normal[2] }, expected.Normal));
  }
  std::printf("sphere, %d rays: largest hit error %.3g (radius %.3g), normal %.3g rad\n", hits,
    worstT, s * a, worstAngle);
  // Measured 2.4e-7 (of t = 3: the candidates' float data) and 7.6e-7
  // rad; tolerances a few times that.
  EXPECT_LE(worstT, 1e-6);
  EXPECT_LE(worstAngle, 3e-6);
  // Negative control: the level set of a kernel weighed c = 1 instead of
  // 1.3 is a sphere farther off than that by orders of magnitude.
  EXPECT_GT(std::abs(LevelRadius(1.0, iso) - s) * a, 1e4 * 1e-6);
}

TEST(FluidKernelClosedForms, AnisotropicKernelHitsAndNormalsAreTheEllipsoid)
{
  // Axes in general position, semi-axes 3 : 1.5 : 0.75 (the anisotropy
  // clamp's largest ratio is 4).
  const Vec e0 = Unit({ 1, 2, 2 });
  const Vec e1 = Unit(Cross(e0, Vec{ 0, 0, 1 }));
  const Vec e2 = Cross(e0, e1);
  const Vec a = { 0.6, 0.3, 0.15 };
  const Vec p = { -1.0, 2.0, 0.25 };
  const double c = 1.1, iso = 0.2;
  const Mat g = KernelMatrix(e0, e1, e2, a);
  const double s = LevelRadius(c, iso);
  FluidSurfaceRayCaster caster;
  SurfaceSettings settings;
  settings.SamplingStep = 0.0125;
  settings.BisectionSteps = 16;
  caster.Build(OneKernel(p, g, e0, e1, e2, a, c), settings);
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  double worstT = 0, worstAngle = 0, worstDifferences = 0;
  int hits = 0;
  for (int i = 0; i < 400; ++i)
  {
    // Aim at a random point of the ellipsoid's interior, 0.9 of the way out along each axis at
    // most.
    const Vec from = Unit({ n(rng), n(rng), n(rng) });
    const Vec o = Add(p, from, 3.0);
    Vec target = p;
    const double w0 = u(rng), w1 = u(rng) * std::sqrt(1 - w0 * w0),
                 w2 = u(rng) * std::sqrt(std::max(0.0, 1 - w0 * w0 - w1 * w1));
    target = Add(Add(Add(target, e0, w0 * s * a[0]), e1, w1 * s * a[1]), e2, w2 * s * a[2]);
    const Vec d = Unit(Add(target, o, -1.0));
    const ClosedFormHit expected = QuadricHit(o, d, p, g, s);
    if (!expected.Hit)
      continue;
    // Skip near-grazing rays (the normal nearly perpendicular to the ray):
    // there the hit point moves a lot for a tiny change of the field.
    if (-Dot(expected.Normal, d) < 0.2)
      continue;
    RayCounters counters;
    const SurfaceHit hit = caster.Trace(o.data(), d.data(), 0.0, 10.0, counters);
    ASSERT_TRUE(hit.Hit) << i;
    ++hits;
    worstT = std::max(worstT, std::abs(hit.T - expected.T));
    const Vec normal{ hit.Normal[0], hit.Normal[1], hit.Normal[2] };
    worstAngle = std::max(worstAngle, AngleBetween(normal, expected.Normal));
    // And against -grad phi by central differences of the field itself.
    const Vec x = Add(o, d, hit.T);
    Vec fd;
    const double step = 1e-6;
    for (int axis = 0; axis < 3; ++axis)
    {
      Vec xp = x, xm = x;
      xp[std::size_t(axis)] += step, xm[std::size_t(axis)] -= step;
      fd[std::size_t(axis)] =
        -(caster.FieldBruteForce(xp.data()) - caster.FieldBruteForce(xm.data())) / (2 * step);
    }
    worstDifferences = std::max(worstDifferences, AngleBetween(normal, Unit(fd)));
  }
  ASSERT_GT(hits, 200);
  // Negative control: the sphere's normal (x - p) / |x - p|, the one a
  // renderer that ignored G's shape would give, is right only along the
  // axes: over these rays it is far off.
  double radialWorst = 0;
  for (int i = 0; i < 50; ++i)
  {
    const Vec from = Unit({ std::cos(i * 0.7), std::sin(i * 0.7), 0.3 * std::cos(i * 1.3) });
    const Vec o = Add(p, from, 3.0);
    const Vec d = Unit(Add(p, o, -1.0));
    const ClosedFormHit expected = QuadricHit(o, d, p, g, s);
    const Vec x = Add(o, d, expected.T);
    radialWorst = std::max(radialWorst, AngleBetween(expected.Normal, Unit(Add(x, p, -1.0))));
  }
  std::printf("ellipsoid, %d rays: largest hit error %.3g, normal %.3g rad (%.3g against "
              "differences of phi); "
              "radial normal off by up to %.3g rad\n",
    hits, worstT, worstAngle, worstDifferences, radialWorst);
  // Measured 2.6e-7 and 3.5e-6 rad (float candidate data); tolerances a
  // few times that.
  EXPECT_LE(worstT, 1e-6);
  EXPECT_LE(worstAngle, 1e-5);
  EXPECT_LE(
    worstDifferences, 1e-9); // measured 1.7e-10: the normal is -grad phi at the hit it reports
  EXPECT_GT(radialWorst, 1e4 * 1e-5)
    << "the negative control: a sphere's normal fails the tolerance";
}

namespace
{
struct Cloud
{
  std::vector<double> XYZ, H, V;
  std::vector<BoundaryKind> Kinds;
  void Add(const Vec& x, double h)
  {
    XYZ.insert(XYZ.end(), x.begin(), x.end());
    H.push_back(h);
    V.insert(V.end(), { 0, 0, 0 });
    Kinds.push_back(BoundaryKind::Boundary); // all thick boundary: every particle a kernel
  }
  KernelOutput Run() const
  {
    KernelInput in;
    in.Count = H.size();
    in.XYZ = XYZ.data();
    in.H = H.data();
    in.Velocity = V.data();
    in.Kinds = Kinds.data();
    return AnisotropicKernels::Compute(in, KernelSettings());
  }
};

Mat KernelG(const KernelOutput& o, std::size_t i)
{
  Mat g;
  for (int k = 0; k < 9; ++k)
    g[std::size_t(k)] = o.G[9 * i + std::size_t(k)];
  return g;
}

/// Largest entry of G - (lambda_axis a a^T + lambda_rest (I - a a^T)).
double DistanceToAxisForm(const Mat& g, const Vec& axis, double lambdaAxis, double lambdaRest)
{
  double m = 0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
    {
      const double aa = axis[std::size_t(r)] * axis[std::size_t(c)];
      const double expected = lambdaAxis * aa + lambdaRest * ((r == c ? 1.0 : 0.0) - aa);
      m = std::max(m, std::abs(g[std::size_t(3 * r + c)] - expected));
    }
  return m;
}
} // namespace

TEST(FluidKernelClosedForms, KernelMatrixOfALineIsAlongTheLine)
{
  // 200 particles on a line along d (general position): the weighted
  // covariance has d as its only non-zero eigenvector, so G = lambda d d^T
  // + 4 lambda (I - d d^T) (the minor axes clamped to 1/k_r = 1/4 of the
  // major one): d is G's eigenvector of the smallest eigenvalue.
  const Vec d = Unit({ 1, 2, 2 });
  Cloud line;
  for (int i = 0; i < 200; ++i)
    line.Add(Add({ 0.5, -0.3, 0.1 }, d, 0.01 * i), 0.12);
  const KernelOutput o = line.Run();
  const std::size_t mid = 100;
  ASSERT_EQ(o.Role[mid], KernelRole::Kernel);
  const Mat g = KernelG(o, mid);
  const double lambda = Dot(d, Mul(g, d));
  const Vec across = Unit(Cross(d, { 0, 0, 1 }));
  EXPECT_NEAR(Dot(across, Mul(g, across)) / lambda, 4.0, 1e-12);
  const double error = DistanceToAxisForm(g, d, lambda, 4 * lambda);
  std::printf("line: G off the closed form by %.3g (lambda %.4g)\n", error, lambda);
  // Measured 1.1e-14 (1.9e-15 lambda): rounding of the eigen solver.
  EXPECT_LE(error, 1e-13 * lambda);
  // The semi-axes: 1 / lambda along d.
  EXPECT_NEAR(o.Stretch[3 * mid], 1 / lambda, 1e-12 / lambda);
  // Negative control: the same form about an axis 1 degree off d fails.
  const double off = 1.0 * M_PI / 180;
  const Vec tilted = Unit(Add(d, across, std::tan(off)));
  EXPECT_GT(DistanceToAxisForm(g, tilted, lambda, 4 * lambda), 1e9 * 1e-13 * lambda);
}

TEST(FluidKernelClosedForms, KernelMatrixOfAPlaneIsAcrossThePlane)
{
  // A 30 x 30 square lattice in the plane with normal n (general
  // position): in-plane covariance isotropic by the lattice's symmetry,
  // none along n, so G = 4 lambda n n^T + lambda (I - n n^T): n is G's
  // eigenvector of the largest eigenvalue, 4 times the others.
  const Vec nrm = Unit({ 1, 1, 1 });
  const Vec u = Unit(Cross(nrm, { 0, 0, 1 }));
  const Vec v = Cross(nrm, u);
  Cloud sheet;
  for (int j = 0; j < 30; ++j)
    for (int i = 0; i < 30; ++i)
      sheet.Add(Add(Add({ 2.0, 1.0, -1.0 }, u, 0.02 * i), v, 0.02 * j), 0.06);
  const KernelOutput o = sheet.Run();
  const std::size_t mid = 15 + 30 * 15;
  ASSERT_EQ(o.Role[mid], KernelRole::Kernel);
  const Mat g = KernelG(o, mid);
  const double lambda = Dot(u, Mul(g, u));
  EXPECT_NEAR(Dot(v, Mul(g, v)) / lambda, 1.0, 1e-12);
  EXPECT_NEAR(Dot(nrm, Mul(g, nrm)) / lambda, 4.0, 1e-12);
  EXPECT_NEAR(Dot(u, Mul(g, v)) / lambda, 0.0, 1e-12);
  const double error = DistanceToAxisForm(g, nrm, 4 * lambda, lambda);
  std::printf("plane: G off the closed form by %.3g (lambda %.4g)\n", error, lambda);
  // Measured 7.8e-14 (5.3e-15 lambda).
  EXPECT_LE(error, 3e-14 * lambda);
  // Negative control: the normal 1 degree off.
  const Vec tilted = Unit(Add(nrm, u, std::tan(M_PI / 180)));
  EXPECT_GT(DistanceToAxisForm(g, tilted, 4 * lambda, lambda), 1e9 * 3e-14 * lambda);
}
