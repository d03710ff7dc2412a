// SPDX-License-Identifier: BSD-3-Clause
#include "AnisotropicKernels.h"

#include "HashGrid.h"
#include "HugePages.h"
#include "SmootherstepKernel.h"
#include "UnionFind.h"

#include <Eigen/Dense>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>
#include <utility>

namespace raysuite
{

namespace
{
using Mat3 = Eigen::Matrix3d;
using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
using Vec3 = Eigen::Vector3d;
using Index = HashGrid<double>::Index;

/// An ellipsoid of influence: semi-axes A (descending) along the columns of R.
struct Ellipsoid
{
  Mat3 R = Mat3::Identity();
  Vec3 A = Vec3::Ones();
};

/// Records the wall-clock time of each step.
class StepClock
{
public:
  explicit StepClock(std::vector<std::pair<std::string, double>>& steps)
    : Steps(steps)
  {
  }
  void Done(const char* step)
  {
    const auto now = std::chrono::steady_clock::now();
    this->Steps.emplace_back(step, std::chrono::duration<double>(now - this->Last).count());
    this->Last = now;
  }

private:
  std::vector<std::pair<std::string, double>>& Steps;
  std::chrono::steady_clock::time_point Last = std::chrono::steady_clock::now();
};

/// Runs body(i) in parallel for i in [begin, end): a rank's share.
template <typename Body>
void ParallelFor(std::size_t begin, std::size_t end, Body body)
{
  if (begin >= end)
  {
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end),
    [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i)
      {
        body(i);
      }
    });
}

/// Per thick particle in the exchanged shape buffer: R row-major, the
/// semi-axes, and 1 when it is an isolated (velocity) kernel.
constexpr std::size_t ShapeStride = 13;

template <typename Vector>
Vec3 At(const Vector& xyz, std::size_t i)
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
/// weights w_j, accumulated in one pass over the neighbours (no list);
/// offsets keep it exact far from the origin.
struct WeightedMoments
{
  double W = 0.0;
  Vec3 M = Vec3::Zero();
  Mat3 S = Mat3::Zero();
  std::size_t Count = 0;

  void Add(const Vec3& y, double w)
  {
    this->W += w;
    this->M += w * y;
    this->S.noalias() += (w * y) * y.transpose();
    ++this->Count;
  }
  Mat3 Covariance() const
  {
    const Vec3 mean = this->M / this->W;
    return this->S / this->W - mean * mean.transpose();
  }
};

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

void KernelArrays::Clear(std::size_t row) const
{
  auto zero = [row](const RealOutput& a, std::size_t stride) { a.Fill(stride, row, 0.0); };
  if (this->Role)
  {
    this->Role[row] = KernelRole::Skipped;
  }
  if (this->Component)
  {
    this->Component[row] = -1;
  }
  if (this->PreprocessedBy)
  {
    this->PreprocessedBy[row] = -1;
  }
  zero(this->Smoothed, 3);
  zero(this->G, 9);
  zero(this->Stretch, 3);
  zero(this->Rotation, 4);
  zero(this->Extent, 3);
  zero(this->Density, 1);
  zero(this->Coefficient, 1);
  zero(this->InnerRadius, 1);
}

KernelOutput AnisotropicKernels::Compute(
  const KernelInput& in, const KernelSettings& s, const RankReduction& ranks)
{
  const std::size_t n = in.Count;
  KernelOutput out;
  out.Role.resize(n);
  out.Component.resize(n);
  out.Smoothed.resize(3 * n);
  out.G.resize(9 * n);
  out.Stretch.resize(3 * n);
  out.Rotation.resize(4 * n);
  out.Extent.resize(3 * n);
  out.Density.resize(n);
  out.Coefficient.resize(n);
  out.InnerRadius.resize(n);
  out.PreprocessedBy.resize(n);
  KernelArrays arrays;
  arrays.Role = out.Role.data();
  arrays.Component = out.Component.data();
  arrays.Smoothed = out.Smoothed.data();
  arrays.G = out.G.data();
  arrays.Stretch = out.Stretch.data();
  arrays.Rotation = out.Rotation.data();
  arrays.Extent = out.Extent.data();
  arrays.Density = out.Density.data();
  arrays.Coefficient = out.Coefficient.data();
  arrays.InnerRadius = out.InnerRadius.data();
  arrays.PreprocessedBy = out.PreprocessedBy.data();
  static_cast<KernelSummary&>(out) = Compute(in, s, arrays, ranks);
  return out;
}

KernelSummary AnisotropicKernels::Compute(
  const KernelInput& in, const KernelSettings& s, const KernelArrays& results, const RankReduction& ranks)
{
  const std::size_t n = in.Count;
  KernelSummary out;
  StepClock clock(out.StepSeconds);
  auto rowOf = [&results](std::size_t i) { return results.Row ? results.Row[i] : std::int64_t(i); };
  const int rank = ranks.GetRank();
  const bool distributed = ranks.GetNumberOfRanks() > 1;

  // Particles with a non-finite position, h or velocity are left out (and
  // counted); the others are compacted so that every loop below is dense.
  LargeVector<Index> valid;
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
    else if (rowOf(i) >= 0)
    {
      results.Clear(std::size_t(rowOf(i)));
    }
  }
  out.Skipped = n - valid.size();
  const std::size_t m = valid.size();
  if (m == 0)
  {
    return out;
  }
  LargeVector<double> compact(3 * m);
  double hSum = 0.0;
  for (std::size_t k = 0; k < m; ++k)
  {
    for (int a = 0; a < 3; ++a)
    {
      compact[3 * k + a] = in.XYZ[3 * std::size_t(valid[k]) + a];
    }
    hSum += in.H[valid[k]];
  }
  HashGrid<double> grid;
  grid.Build(compact.data(), m, hSum / double(m));
  // From here on particle k is the k-th in the grid's cell order, so the
  // neighbours a query visits are also neighbours in every array below.
  // Within a cell particles are ordered by their data (position, h, kind,
  // velocity): the whole computation, and so every bit of its result, is
  // then independent of the input order (and of how ranks split it).
  {
    // Positions first: the rest of the data is read only for coincident points.
    auto less = [&](Index a, Index b) {
      for (int c = 0; c < 3; ++c)
      {
        if (compact[3 * a + c] != compact[3 * b + c])
        {
          return compact[3 * a + c] < compact[3 * b + c];
        }
      }
      const std::size_t i = valid[a], j = valid[b];
      auto velocity = [&in](std::size_t p, int c) { return in.Velocity ? in.Velocity[3 * p + c] : 0.0; };
      return std::make_tuple(in.H[i], int(in.Kinds[i]), velocity(i, 0), velocity(i, 1), velocity(i, 2)) <
        std::make_tuple(in.H[j], int(in.Kinds[j]), velocity(j, 0), velocity(j, 1), velocity(j, 2));
    };
    const std::vector<Index> order = grid.AdoptSortedOrder(less);
    LargeVector<Index> callerIndex(m);
    for (std::size_t k = 0; k < m; ++k)
    {
      callerIndex[k] = valid[order[k]];
    }
    valid.swap(callerIndex);
  }
  // Positions from the grid's sorted copy (no copy of our own); velocities
  // are read from the input where an isolated kernel needs one.
  LargeVector<double>().swap(compact);
  const double* const x = grid.GetSortedPoints();
  LargeVector<double> h(m);
  LargeVector<BoundaryKind> kind(m);
  ParallelFor(0, m, [&](std::size_t k) {
    const std::size_t i = valid[k];
    h[k] = in.H[i];
    kind[k] = in.Kinds[i];
  });
  auto velocityOf = [&in, &valid](std::size_t k) {
    const std::size_t i = valid[k];
    return in.Velocity ? Vec3(in.Velocity[3 * i], in.Velocity[3 * i + 1], in.Velocity[3 * i + 2]) : Vec3::Zero();
  };
  clock.Done("search structure");

  // Thick boundary: within r_b h_i of a boundary (free surface, wall or
  // isolated) particle i. Each boundary particle marks its own r_b h_i ball
  // (relaxed atomic stores of the same value: no race, and no query wider
  // than needed when h varies); the ranks' marks are or-reduced.
  const std::vector<std::size_t> particleShare = ranks.Shares(m);
  LargeVector<std::uint8_t> thick(m, 0);
  {
    std::vector<std::atomic<std::uint8_t>> marks(m);
    ParallelFor(particleShare[rank], particleShare[rank + 1], [&](std::size_t i) {
      if (kind[i] != BoundaryKind::Inner)
      {
        grid.ForEachInRadius(&x[3 * i], s.ThickBoundaryRadius * h[i],
          [&](Index j, double) { marks[j].store(1, std::memory_order_relaxed); });
      }
    });
    for (std::size_t k = 0; k < m; ++k)
    {
      thick[k] = marks[k].load(std::memory_order_relaxed);
    }
  }
  ranks.Or(thick.data(), m);
  LargeVector<Index> thickList;
  LargeVector<std::int32_t> local(m, -1);
  for (std::size_t k = 0; k < m; ++k)
  {
    if (thick[k])
    {
      local[k] = std::int32_t(thickList.size());
      thickList.push_back(Index(k));
    }
  }
  const std::size_t t = thickList.size();
  const std::vector<std::size_t> share = ranks.Shares(t);
  const std::size_t first = share[rank], last = share[rank + 1];
  clock.Done("thick boundary");

  // Connected components of the thick boundary: i and j are connected when
  // |x_i - x_j| <= r_cc h_i (thesis 3.4.2), union-find over the edges
  // gathered in parallel from each particle's own r_cc h_i ball. Each rank
  // joins the edges of its share; the partial labelings (a root per
  // particle) are then merged by the same union-find.
  tbb::enumerable_thread_specific<std::vector<std::pair<Index, Index>>> edges;
  ParallelFor(first, last, [&](std::size_t a) {
    const Index i = thickList[a];
    auto& mine = edges.local();
    grid.ForEachInRadius(&x[3 * i], s.ComponentRadius * h[i], [&](Index j, double d2) {
      // A pair within both radii is kept once, from its lower index.
      const double rj = s.ComponentRadius * h[j];
      if (thick[j] && (j > i || (j < i && d2 > rj * rj)))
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
  if (distributed)
  {
    std::vector<std::uint32_t> roots(t);
    for (std::size_t a = 0; a < t; ++a)
    {
      roots[a] = sets.Find(std::uint32_t(a));
    }
    const std::vector<std::uint32_t> all = ranks.AllGather(roots);
    for (std::size_t r = 0; r < all.size(); r += t)
    {
      for (std::size_t a = 0; a < t; ++a)
      {
        sets.Union(std::uint32_t(a), all[r + a]);
      }
    }
  }
  // Numbered in the grid's order: independent of the input order.
  const std::vector<std::int32_t> label = sets.Labels();
  out.Components = label.empty() ? 0 : std::size_t(*std::max_element(label.begin(), label.end()) + 1);
  LargeVector<std::int32_t> component(m, -1);
  for (std::size_t a = 0; a < t; ++a)
  {
    component[thickList[a]] = label[a];
  }
  // Inner particles belong to every component (thesis 3.4.2).
  auto sameComponent = [&](Index i, Index j) { return !thick[j] || component[j] == component[i]; };
  clock.Done("components");

  // One Laplacian smoothing pass (eq. 3.4, 3.5) of thick particles, and
  // their neighbour counts within h for the isolated test (needed only by
  // the same share's kernels, so not exchanged).
  LargeVector<double> moved(3 * t, 0.0);
  LargeVector<std::uint32_t> neighbors(t, 0);
  ParallelFor(first, last, [&](std::size_t a) {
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
    neighbors[a] = count;
    const double lambda = count < s.FewNeighbors ? s.LambdaFewNeighbors : s.Lambda;
    const Vec3 p = xi + lambda * sum / sw; // sw >= 1: the particle itself
    std::copy_n(p.data(), 3, &moved[3 * a]);
  });
  std::vector<std::size_t> blocks(share.size());
  std::transform(share.begin(), share.end(), blocks.begin(), [](std::size_t o) { return 3 * o; });
  ranks.AllGatherBlocks(moved.data(), blocks);
  // Smoothed positions: moved for thick particles, x for inner ones.
  auto smoothed = [&](Index j) { return thick[j] ? At(moved, std::size_t(local[j])) : At(x, j); };
  clock.Done("smoothing");

  // Kernel scaling k_s(h) from a deterministic, evenly spread sample of
  // inner particles with full neighbourhoods; the samples are split over
  // the ranks too and gathered, so every rank fits the same curve.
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
  const std::vector<std::size_t> sampleShare = ranks.Shares(samples);
  std::vector<double> sampled(2 * samples, 0.0); // h, k_s
  ParallelFor(sampleShare[rank], sampleShare[rank + 1], [&](std::size_t a) {
    const Index i = innerList[a * stride];
    WeightedMoments moments;
    const Vec3 xi = At(x, i);
    grid.ForEachInRadius(&x[3 * i], h[i], [&](Index j, double d2) {
      const double q = std::sqrt(d2) / h[i];
      moments.Add(At(x, j) - xi, 1.0 - q * q * q);
    });
    sampled[2 * a] = h[i];
    if (moments.Count > s.FewNeighbors) // the particle itself is counted
    {
      const double det = moments.Covariance().determinant();
      sampled[2 * a + 1] = det > 0.0 ? std::cbrt(1.0 / det) : 0.0;
    }
  });
  std::transform(sampleShare.begin(), sampleShare.end(), blocks.begin(),
    [](std::size_t o) { return 2 * o; });
  ranks.AllGatherBlocks(sampled.data(), blocks);
  std::vector<double> sampleH(samples), sampleKs(samples);
  for (std::size_t a = 0; a < samples; ++a)
  {
    sampleH[a] = sampled[2 * a];
    sampleKs[a] = sampled[2 * a + 1];
  }
  out.Scaling.Fit(sampleH, sampleKs, s.ScalingBuckets, s.ScalingDegree);
  clock.Done("kernel scaling");

  // Anisotropic kernels: weighted PCA on smoothed positions (neighbours as
  // found on the unsmoothed ones, as the thesis reuses its cache), or the
  // velocity-stretched ellipsoid of isolated particles.
  LargeVector<double> shapes(ShapeStride * t, 0.0);
  ParallelFor(first, last, [&](std::size_t a) {
    const Index i = thickList[a];
    Ellipsoid e;
    bool pca = neighbors[a] >= s.FewNeighbors;
    if (pca)
    {
      WeightedMoments moments;
      const Vec3 si = At(moved, a);
      grid.ForEachInRadius(&x[3 * i], h[i], [&](Index j, double) {
        const Vec3 y = smoothed(j) - si;
        const double q = y.norm() / h[i];
        if (q < 1.0 && sameComponent(i, j))
        {
          moments.Add(y, 1.0 - q * q * q);
        }
      });
      pca = PcaEllipsoid(moments.Covariance(), h[i], out.Scaling.Evaluate(h[i]),
        s.AnisotropyRatio, e);
    }
    if (!pca)
    {
      e = IsolatedEllipsoid(velocityOf(i), h[i], s);
    }
    double* p = &shapes[ShapeStride * a];
    Eigen::Map<RowMat3> rotation(p);
    Eigen::Map<Vec3> axes(p + 9);
    rotation = e.R;
    axes = e.A;
    p[12] = pca ? 0.0 : 1.0;
  });
  std::transform(share.begin(), share.end(), blocks.begin(),
    [](std::size_t o) { return ShapeStride * o; });
  ranks.AllGatherBlocks(shapes.data(), blocks);
  auto longestAxis = [&shapes](std::size_t a) { return shapes[ShapeStride * a + 9]; };
  clock.Done("kernels");

  // Densities (eq. 3.2) over the thick boundary. rho_i sums the kernels j
  // whose ellipsoid reaches the smoothed position of i, so a query must
  // reach as far as the longest semi-axis. Kernels are split into classes of
  // similar longest semi-axis (factor sqrt 2 apart), each with its own grid
  // and query radius: a few long splash kernels no longer make every query
  // visit (2.5 h)^3 worth of particles.
  LargeVector<Mat3> g(t);
  LargeVector<double> detG(t);
  double maxAxis = 0.0, minAxis = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < t; ++a)
  {
    maxAxis = std::max(maxAxis, longestAxis(a));
    minAxis = std::min(minAxis, longestAxis(a));
  }
  out.MaxSemiAxis = maxAxis;
  ParallelFor(0, t, [&](std::size_t a) {
    const Eigen::Map<const RowMat3> rotation(&shapes[ShapeStride * a]);
    const Eigen::Map<const Vec3> axes(&shapes[ShapeStride * a + 9]);
    g[a] = rotation * axes.cwiseInverse().asDiagonal() * rotation.transpose();
    detG[a] = 1.0 / axes.prod();
  });
  const int classes = t ? 1 + int(std::floor(2.0 * std::log2(maxAxis / minAxis))) : 0;
  std::vector<std::vector<Index>> members(classes);
  for (std::size_t a = 0; a < t; ++a)
  {
    const int c = std::min(classes - 1, int(std::floor(2.0 * std::log2(longestAxis(a) / minAxis))));
    members[c].push_back(Index(a));
  }
  LargeVector<double> rho(t, 0.0);
  LargeVector<double> classXYZ;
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
      reach = std::max(reach, longestAxis(list[k]));
      std::copy_n(&moved[3 * list[k]], 3, &classXYZ[3 * k]);
    }
    HashGrid<double> kernelGrid;
    kernelGrid.Build(classXYZ.data(), list.size(), reach);
    ParallelFor(first, last, [&](std::size_t a) {
      const Vec3 si = At(moved, a);
      double sum = 0.0;
      kernelGrid.ForEachInRadius(si.data(), reach, [&](Index k, double d2) {
        const Index b = list[k];
        const double longest = longestAxis(b);
        if (d2 < longest * longest) // else outside b's ellipsoid: P = 0
        {
          sum += detG[b] * ReversedSmootherstep((g[b] * (si - At(classXYZ, k))).norm());
        }
      });
      rho[a] += sum; // in total >= det(G_a): the particle itself at distance 0
    });
  }
  ranks.AllGatherBlocks(rho.data(), share);
  clock.Done("densities");

  // Scatter into the caller's rows.
  auto put = [](const RealOutput& array, std::size_t width, std::int64_t row, const double* values) {
    array.Put(width, std::size_t(row), values);
  };
  const double zeros[9] = { 0, 0, 0, 0, 0, 0, 0, 0, 0 };
  ParallelFor(0, m, [&](std::size_t k) {
    const std::int64_t row = rowOf(valid[k]);
    if (row < 0)
    {
      return;
    }
    const std::size_t r = std::size_t(row);
    if (!thick[k])
    {
      const double radius = s.InnerSphereScale * h[k];
      put(results.Smoothed, 3, row, &x[3 * k]);
      put(results.G, 9, row, zeros);
      put(results.Stretch, 3, row, zeros);
      put(results.Rotation, 4, row, zeros);
      put(results.Extent, 3, row, zeros);
      put(results.Density, 1, row, zeros);
      put(results.Coefficient, 1, row, zeros);
      put(results.InnerRadius, 1, row, &radius);
      if (results.Role)
      {
        results.Role[r] = KernelRole::InnerSphere;
      }
      if (results.Component)
      {
        results.Component[r] = -1;
      }
      if (results.PreprocessedBy)
      {
        results.PreprocessedBy[r] = -1;
      }
      return;
    }
    const std::size_t a = std::size_t(local[k]);
    const double* shapeA = &shapes[ShapeStride * a];
    const Eigen::Map<const RowMat3> rotation(shapeA);
    const Eigen::Map<const Vec3> axes(shapeA + 9);
    if (results.Role)
    {
      results.Role[r] = KernelRole::Kernel;
    }
    if (results.Component)
    {
      results.Component[r] = component[k];
    }
    if (results.PreprocessedBy)
    {
      results.PreprocessedBy[r] = std::int32_t(
        std::upper_bound(share.begin(), share.end(), a) - share.begin() - 1);
    }
    const RowMat3 gRow = g[a];
    const Mat3 inverse = rotation * axes.asDiagonal() * rotation.transpose();
    const Vec3 extent(inverse.row(0).norm(), inverse.row(1).norm(), inverse.row(2).norm()); // eq. 3.11
    const Eigen::Quaterniond q{ Mat3(rotation) };
    const double wxyz[4] = { q.w(), q.x(), q.y(), q.z() };
    const double coefficient = detG[a] / rho[a];
    put(results.Smoothed, 3, row, &moved[3 * a]);
    put(results.G, 9, row, gRow.data());
    put(results.Stretch, 3, row, axes.data());
    put(results.Rotation, 4, row, wxyz);
    put(results.Extent, 3, row, extent.data());
    put(results.Density, 1, row, &rho[a]);
    put(results.Coefficient, 1, row, &coefficient);
    put(results.InnerRadius, 1, row, zeros);
  });
  out.Kernels = t;
  out.Inner = m - t;
  for (std::size_t a = 0; a < t; ++a)
  {
    out.IsolatedKernels += shapes[ShapeStride * a + 12] != 0.0;
  }
  clock.Done("output");
  return out;
}

} // namespace raysuite
