// SPDX-License-Identifier: BSD-3-Clause
#include "AnisotropicKernels.h"

#include "HashGrid.h"
#include "SmootherstepKernel.h"
#include "UnionFind.h"

#include <Eigen/Dense>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

namespace raysuite
{

namespace
{
using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
using Index = HashGrid<double>::Index;

/// An ellipsoid of influence: semi-axes A (descending) along the columns of R.
struct Ellipsoid
{
  Mat3 R = Mat3::Identity();
  Vec3 A = Vec3::Ones();
};

template <typename Body>
void ParallelFor(std::size_t count, Body body)
{
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count),
    [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i)
      {
        body(i);
      }
    });
}

Vec3 At(const std::vector<double>& xyz, std::size_t i)
{
  return Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
}

/// Isolated particles (thesis eq. 3.10): stretched by m_a along the velocity,
/// m_b = sqrt(1 / m_a) across it, scaled by k_n. A zero or non-finite
/// velocity gives a sphere; the basis is built from v directly, so v along
/// -x (a 180 degree turn of e_x) is as stable as any other direction.
Ellipsoid IsolatedEllipsoid(const Vec3& v, double h, const KernelSettings& s)
{
  const double speed = v.stableNorm(); // |v| of 1e300 must not overflow
  Vec3 dir = Vec3::UnitX();
  double ma = 1.0;
  if (std::isfinite(speed) && speed > 0.0)
  {
    dir = v / speed;
    const double vn = std::min(speed / h, s.MaxNormalizedVelocity);
    ma = 1.0 + s.MaxDeformation * vn / s.MaxNormalizedVelocity;
  }
  const double mb = std::sqrt(1.0 / ma);
  const Vec3 helper = std::abs(dir.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e2 = dir.cross(helper).normalized();
  Ellipsoid e;
  e.R.col(0) = dir;
  e.R.col(1) = e2;
  e.R.col(2) = dir.cross(e2);
  e.A = h * s.IsolatedSize * Vec3(ma, mb, mb);
  return e;
}

/// Weighted covariance (eq. 3.6, 3.7) of offsets y_j = x_j - x_i with
/// weights w_j; offsets keep it exact far from the origin.
Mat3 WeightedCovariance(const std::vector<std::pair<Vec3, double>>& yw)
{
  double sw = 0.0;
  Vec3 mean = Vec3::Zero();
  for (const auto& [y, w] : yw)
  {
    sw += w;
    mean += w * y;
  }
  mean /= sw;
  Mat3 c = Mat3::Zero();
  for (const auto& [y, w] : yw)
  {
    const Vec3 d = y - mean;
    c += w * d * d.transpose();
  }
  return c / sw;
}

/// Eigen-decomposition of a covariance with the anisotropy clamp (eq. 3.8,
/// 3.9): semi-axes h k_s sigma~_k, where sigma~_{2,3} >= sigma_1 / k_r.
/// Returns false when the neighbourhood has no extent (coincident points).
bool PcaEllipsoid(const Mat3& c, double h, double ks, double kr, Ellipsoid& e)
{
  const Eigen::SelfAdjointEigenSolver<Mat3> solver(c);
  if (solver.info() != Eigen::Success)
  {
    return false;
  }
  // Ascending from Eigen; descending here.
  Vec3 sigma(solver.eigenvalues()(2), solver.eigenvalues()(1), solver.eigenvalues()(0));
  Mat3 r;
  r.col(0) = solver.eigenvectors().col(2);
  r.col(1) = solver.eigenvectors().col(1);
  r.col(2) = solver.eigenvectors().col(0);
  const double tiny = 1e-9 * h; // relative to h: scale invariant
  if (!(sigma(0) > tiny * tiny) || !std::isfinite(sigma(0)))
  {
    return false;
  }
  for (int k = 1; k < 3; ++k)
  {
    sigma(k) = std::max(sigma(k), sigma(0) / kr);
  }
  if (r.determinant() < 0.0)
  {
    r.col(2) = -r.col(2);
  }
  e.R = r;
  e.A = h * ks * sigma;
  return true;
}
} // namespace

KernelOutput AnisotropicKernels::Compute(const KernelInput& in, const KernelSettings& s)
{
  const std::size_t n = in.Count;
  KernelOutput out;
  out.Role.assign(n, KernelRole::Skipped);
  out.Component.assign(n, -1);
  out.Smoothed.assign(3 * n, 0.0);
  out.G.assign(9 * n, 0.0);
  out.Stretch.assign(3 * n, 0.0);
  out.Rotation.assign(4 * n, 0.0);
  out.Extent.assign(3 * n, 0.0);
  out.Density.assign(n, 0.0);
  out.Coefficient.assign(n, 0.0);
  out.InnerRadius.assign(n, 0.0);

  // Particles with a non-finite position, h or velocity are left out (and
  // counted); the others are compacted so that every loop below is dense.
  std::vector<Index> valid;
  for (std::size_t i = 0; i < n; ++i)
  {
    bool ok = std::isfinite(in.H[i]) && in.H[i] > 0.0;
    for (int a = 0; a < 3; ++a)
    {
      ok = ok && std::isfinite(in.XYZ[3 * i + a]) &&
        (!in.Velocity || std::isfinite(in.Velocity[3 * i + a]));
    }
    if (ok)
    {
      valid.push_back(Index(i));
    }
  }
  out.Skipped = n - valid.size();
  const std::size_t m = valid.size();
  if (m == 0)
  {
    return out;
  }
  std::vector<double> x(3 * m), h(m), v(3 * m, 0.0);
  std::vector<BoundaryKind> kind(m);
  for (std::size_t k = 0; k < m; ++k)
  {
    const std::size_t i = valid[k];
    for (int a = 0; a < 3; ++a)
    {
      x[3 * k + a] = in.XYZ[3 * i + a];
      v[3 * k + a] = in.Velocity ? in.Velocity[3 * i + a] : 0.0;
    }
    h[k] = in.H[i];
    kind[k] = in.Kinds[i];
  }
  const double hMean = std::accumulate(h.begin(), h.end(), 0.0) / double(m);
  HashGrid<double> grid;
  grid.Build(x.data(), m, hMean);

  // Thick boundary: within r_b h_i of a boundary (free surface, wall or
  // isolated) particle i. Each boundary particle marks its own r_b h_i ball
  // (relaxed atomic stores of the same value: no race, and no query wider
  // than needed when h varies).
  std::vector<std::atomic<std::uint8_t>> marks(m);
  ParallelFor(m, [&](std::size_t i) {
    if (kind[i] != BoundaryKind::Inner)
    {
      grid.ForEachInRadius(&x[3 * i], s.ThickBoundaryRadius * h[i],
        [&](Index j, double) { marks[j].store(1, std::memory_order_relaxed); });
    }
  });
  std::vector<std::uint8_t> thick(m);
  for (std::size_t k = 0; k < m; ++k)
  {
    thick[k] = marks[k].load(std::memory_order_relaxed);
  }

  // Connected components of the thick boundary: i and j are connected when
  // |x_i - x_j| <= r_cc h_i (thesis 3.4.2), union-find over the edges
  // gathered in parallel from each particle's own r_cc h_i ball.
  std::vector<Index> thickList;
  std::vector<std::int32_t> local(m, -1);
  for (std::size_t k = 0; k < m; ++k)
  {
    if (thick[k])
    {
      local[k] = std::int32_t(thickList.size());
      thickList.push_back(Index(k));
    }
  }
  const std::size_t t = thickList.size();
  tbb::enumerable_thread_specific<std::vector<std::pair<Index, Index>>> edges;
  ParallelFor(t, [&](std::size_t a) {
    const Index i = thickList[a];
    auto& mine = edges.local();
    grid.ForEachInRadius(&x[3 * i], s.ComponentRadius * h[i], [&](Index j, double) {
      if (j != i && thick[j])
      {
        mine.emplace_back(Index(a), Index(local[j]));
      }
    });
  });
  UnionFind sets(t);
  for (const auto& mine : edges)
  {
    for (const auto& [a, b] : mine)
    {
      sets.Union(a, b);
    }
  }
  const std::vector<std::int32_t> label = sets.Labels();
  out.Components = label.empty() ? 0 : std::size_t(*std::max_element(label.begin(), label.end()) + 1);
  std::vector<std::int32_t> component(m, -1);
  for (std::size_t a = 0; a < t; ++a)
  {
    component[thickList[a]] = label[a];
  }
  // Inner particles belong to every component (thesis 3.4.2).
  auto sameComponent = [&](Index i, Index j) { return !thick[j] || component[j] == component[i]; };

  // One Laplacian smoothing pass (eq. 3.4, 3.5) of thick particles, and
  // their neighbour counts within h for the isolated test.
  std::vector<double> smooth = x;
  std::vector<std::uint32_t> neighbors(m, 0);
  ParallelFor(t, [&](std::size_t a) {
    const Index i = thickList[a];
    const double rs = s.SmoothingRadius * h[i];
    double sw = 0.0;
    Vec3 sum = Vec3::Zero();
    const Vec3 xi = At(x, i);
    std::uint32_t count = 0;
    grid.ForEachInRadius(&x[3 * i], rs, [&](Index j, double d2) {
      const double d = std::sqrt(d2);
      count += (j != i && d <= h[i]);
      if (d < rs && sameComponent(i, j))
      {
        const double q = d / rs;
        const double w = 1.0 - q * q * q;
        sw += w;
        sum += w * (At(x, j) - xi);
      }
    });
    neighbors[i] = count;
    const double lambda = count < s.FewNeighbors ? s.LambdaFewNeighbors : s.Lambda;
    const Vec3 moved = xi + lambda * sum / sw; // sw >= 1: the particle itself
    for (int c = 0; c < 3; ++c)
    {
      smooth[3 * i + c] = moved(c);
    }
  });

  // Kernel scaling k_s(h) from a deterministic, evenly spread sample of
  // inner particles with full neighbourhoods.
  std::vector<Index> innerList;
  for (std::size_t k = 0; k < m; ++k)
  {
    if (!thick[k])
    {
      innerList.push_back(Index(k));
    }
  }
  const std::size_t stride =
    std::max<std::size_t>(1, innerList.size() / std::max<std::size_t>(s.ScalingSamples, 1));
  const std::size_t samples = innerList.empty() ? 0 : (innerList.size() + stride - 1) / stride;
  std::vector<double> sampleH(samples), sampleKs(samples, 0.0);
  ParallelFor(samples, [&](std::size_t a) {
    const Index i = innerList[a * stride];
    std::vector<std::pair<Vec3, double>> yw;
    const Vec3 xi = At(x, i);
    grid.ForEachInRadius(&x[3 * i], h[i], [&](Index j, double d2) {
      const double q = std::sqrt(d2) / h[i];
      yw.emplace_back(At(x, j) - xi, 1.0 - q * q * q);
    });
    sampleH[a] = h[i];
    if (yw.size() > s.FewNeighbors) // the particle itself is in yw
    {
      const double det = WeightedCovariance(yw).determinant();
      sampleKs[a] = det > 0.0 ? std::cbrt(1.0 / det) : 0.0;
    }
  });
  out.Scaling.Fit(sampleH, sampleKs, s.ScalingBuckets, s.ScalingDegree);

  // Anisotropic kernels: weighted PCA on smoothed positions (neighbours as
  // found on the unsmoothed ones, as the thesis reuses its cache), or the
  // velocity-stretched ellipsoid of isolated particles.
  std::vector<Ellipsoid> shape(t);
  std::vector<std::uint8_t> isolated(t, 0);
  ParallelFor(t, [&](std::size_t a) {
    const Index i = thickList[a];
    Ellipsoid e;
    bool pca = neighbors[i] >= s.FewNeighbors;
    if (pca)
    {
      std::vector<std::pair<Vec3, double>> yw;
      const Vec3 si = At(smooth, i);
      grid.ForEachInRadius(&x[3 * i], h[i], [&](Index j, double) {
        const Vec3 y = At(smooth, j) - si;
        const double q = y.norm() / h[i];
        if (q < 1.0 && sameComponent(i, j))
        {
          yw.emplace_back(y, 1.0 - q * q * q);
        }
      });
      pca = PcaEllipsoid(WeightedCovariance(yw), h[i], out.Scaling.Evaluate(h[i]),
        s.AnisotropyRatio, e);
    }
    if (!pca)
    {
      e = IsolatedEllipsoid(At(v, i), h[i], s);
    }
    isolated[a] = !pca;
    shape[a] = e;
  });

  // Densities (eq. 3.2) over the thick boundary. rho_i sums the kernels j
  // whose ellipsoid reaches the smoothed position of i, so a query must
  // reach as far as the longest semi-axis. Kernels are split into classes of
  // similar longest semi-axis (factor sqrt 2 apart), each with its own grid
  // and query radius: a few long splash kernels no longer make every query
  // visit (2.5 h)^3 worth of particles.
  std::vector<Mat3> g(t);
  std::vector<double> detG(t);
  double maxAxis = 0.0, minAxis = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < t; ++a)
  {
    maxAxis = std::max(maxAxis, shape[a].A(0));
    minAxis = std::min(minAxis, shape[a].A(0));
  }
  out.MaxSemiAxis = maxAxis;
  ParallelFor(t, [&](std::size_t a) {
    g[a] = shape[a].R * shape[a].A.cwiseInverse().asDiagonal() * shape[a].R.transpose();
    detG[a] = 1.0 / shape[a].A.prod();
  });
  const int classes = t ? 1 + int(std::floor(2.0 * std::log2(maxAxis / minAxis))) : 0;
  std::vector<std::vector<Index>> members(classes);
  for (std::size_t a = 0; a < t; ++a)
  {
    const int c = std::min(classes - 1, int(std::floor(2.0 * std::log2(shape[a].A(0) / minAxis))));
    members[c].push_back(Index(a));
  }
  std::vector<double> rho(t, 0.0);
  std::vector<double> classXYZ;
  for (int c = 0; c < classes; ++c)
  {
    const auto& list = members[c];
    if (list.empty())
    {
      continue;
    }
    double reach = 0.0;
    classXYZ.resize(3 * list.size());
    for (std::size_t k = 0; k < list.size(); ++k)
    {
      reach = std::max(reach, shape[list[k]].A(0));
      for (int d = 0; d < 3; ++d)
      {
        classXYZ[3 * k + d] = smooth[3 * thickList[list[k]] + d];
      }
    }
    HashGrid<double> kernelGrid;
    kernelGrid.Build(classXYZ.data(), list.size(), reach);
    ParallelFor(t, [&](std::size_t a) {
      const Vec3 si = At(smooth, thickList[a]);
      double sum = 0.0;
      kernelGrid.ForEachInRadius(si.data(), reach, [&](Index k, double) {
        const Index b = list[k];
        sum += detG[b] * ReversedSmootherstep((g[b] * (si - At(classXYZ, k))).norm());
      });
      rho[a] += sum; // in total >= det(G_a): the particle itself at distance 0
    });
  }

  // Scatter into the caller's order.
  for (std::size_t k = 0; k < m; ++k)
  {
    const std::size_t i = valid[k];
    for (int c = 0; c < 3; ++c)
    {
      out.Smoothed[3 * i + c] = smooth[3 * k + c];
    }
    if (!thick[k])
    {
      out.Role[i] = KernelRole::InnerSphere;
      out.InnerRadius[i] = s.InnerSphereScale * h[k];
      ++out.Inner;
      continue;
    }
    const std::size_t a = std::size_t(local[k]);
    const Ellipsoid& e = shape[a];
    out.Role[i] = KernelRole::Kernel;
    out.Component[i] = component[k];
    ++out.Kernels;
    out.IsolatedKernels += isolated[a];
    const Mat3 inverse = e.R * e.A.asDiagonal() * e.R.transpose();
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        out.G[9 * i + 3 * r + c] = g[a](r, c);
      }
      out.Extent[3 * i + r] = inverse.row(r).norm(); // eq. 3.11
      out.Stretch[3 * i + r] = e.A(r);
    }
    const Eigen::Quaterniond q(e.R);
    out.Rotation[4 * i] = q.w();
    out.Rotation[4 * i + 1] = q.x();
    out.Rotation[4 * i + 2] = q.y();
    out.Rotation[4 * i + 3] = q.z();
    out.Density[i] = rho[a];
    out.Coefficient[i] = detG[a] / rho[a];
  }
  return out;
}

} // namespace raysuite
