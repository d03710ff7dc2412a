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
#include <cstring>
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

/// The inner particles of `inner` a hash of their position and h selects,
/// about `wanted` of the `total` over all ranks: a sample that depends on
/// the particles' data only.
std::vector<HashGrid<double>::Index> SampledInner(const std::vector<HashGrid<double>::Index>& inner,
  std::uint64_t total, std::size_t wanted, const double* x, const double* h)
{
  if (total <= wanted)
  {
    return inner;
  }
  const double threshold = double(wanted) / double(total) * 18446744073709551615.0;
  std::vector<HashGrid<double>::Index> out;
  for (const auto i : inner)
  {
    std::uint64_t z = 0x9E3779B97F4A7C15ULL;
    for (const double v : { x[3 * i], x[3 * i + 1], x[3 * i + 2], h[i] })
    {
      std::uint64_t bits = 0;
      std::memcpy(&bits, &v, sizeof bits);
      z ^= bits + 0x9E3779B97F4A7C15ULL + (z << 6) + (z >> 2);
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
      z ^= z >> 31;
    }
    if (double(z) < threshold)
    {
      out.push_back(i);
    }
  }
  return out;
}

/// Every rank's `mine`, rank after rank (the ranks' sizes may differ).
std::vector<double> GatheredBlocks(const std::vector<double>& mine, const RankReduction& ranks)
{
  const int count = ranks.GetNumberOfRanks();
  std::vector<std::uint64_t> sizes(std::size_t(count), 0);
  sizes[std::size_t(ranks.GetRank())] = mine.size();
  ranks.Sum(sizes);
  std::vector<std::size_t> offsets(std::size_t(count) + 1, 0);
  for (int r = 0; r < count; ++r)
  {
    offsets[std::size_t(r) + 1] = offsets[std::size_t(r)] + std::size_t(sizes[std::size_t(r)]);
  }
  std::vector<double> all(offsets.back(), 0.0);
  std::copy(mine.begin(), mine.end(), all.begin() + std::ptrdiff_t(offsets[std::size_t(ranks.GetRank())]));
  ranks.AllGatherBlocks(all.data(), offsets);
  return all;
}

/// A density class's query reach (its longest semi-axis) and the lower
/// corner of its kernels' grid, over the members `counted` selects, reduced
/// over ranks when given (collective then, also for an empty list). 0: no
/// counted member anywhere.
template <typename Axis, typename Counted>
double ClassReach(const std::vector<HashGrid<double>::Index>& list, Axis longestAxis, const LargeVector<double>& moved,
  const RankReduction* ranks, Counted counted, std::array<double, 3>& corner)
{
  double reach = 0.0;
  corner.fill(std::numeric_limits<double>::infinity());
  for (const auto b : list)
  {
    if (counted(b))
    {
      reach = std::max(reach, longestAxis(b));
      for (int a = 0; a < 3; ++a)
      {
        corner[std::size_t(a)] = std::min(corner[std::size_t(a)], moved[3 * b + std::size_t(a)]);
      }
    }
  }
  if (ranks)
  {
    reach = ranks->Max(reach);
    for (double& c : corner)
    {
      c = ranks->Min(c);
    }
  }
  return reach;
}

/// The components of the thick particles (label per entry of thickList)
/// merged over the ranks by `merge`; components becomes their global count.
std::vector<std::int32_t> MergedLabels(const ComponentMerge& merge, const std::vector<std::int32_t>& label,
  const LargeVector<HashGrid<double>::Index>& thickList, const LargeVector<HashGrid<double>::Index>& valid,
  const HashGrid<double>& grid, const KernelInput& in, std::size_t& components)
{
  std::vector<std::int32_t> byInput(in.Count, -1);
  std::vector<ParticleOrderKey> first(components);
  const double* x = grid.GetSortedPoints();
  for (std::size_t a = 0; a < thickList.size(); ++a)
  {
    const auto k = thickList[a];
    const std::size_t i = valid[k];
    byInput[i] = label[a];
    if (i < in.Owned)
    {
      ParticleOrderKey key;
      key.Cell = grid.GetCellKey(k);
      key.Data = { x[3 * k], x[3 * k + 1], x[3 * k + 2], in.H[i], double(in.Kinds[i]),
        in.Velocity ? in.Velocity[3 * i] : 0.0, in.Velocity ? in.Velocity[3 * i + 1] : 0.0,
        in.Velocity ? in.Velocity[3 * i + 2] : 0.0 };
      ParticleOrderKey& f = first[std::size_t(label[a])];
      f = std::min(f, key);
    }
  }
  const std::vector<std::int32_t> merged = merge.Merge(byInput, first, components);
  std::vector<std::int32_t> out(thickList.size());
  for (std::size_t a = 0; a < thickList.size(); ++a)
  {
    out[a] = merged[valid[thickList[a]]];
  }
  return out;
}

/// Runs body(i) in parallel for i in [begin, end).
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
  // Ghosted: this rank holds its own particles and ghosts around them and
  // works on all of them; ranks only reduce. Else it works on all it holds.
  const bool ghosted = in.Owned != KernelInput::AllOwned;
  auto own = [&in](std::size_t i) { return i < in.Owned; };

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
  if (m == 0 && !ghosted) // a ghosted rank without particles still takes part in the reductions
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
  const double cell = in.CellSize > 0.0 ? in.CellSize : hSum / double(m);
  if (in.GridOrigin)
  {
    grid.Build(compact.data(), m, cell, { in.GridOrigin[0], in.GridOrigin[1], in.GridOrigin[2] });
  }
  else
  {
    grid.Build(compact.data(), m, cell);
  }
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
  // than needed when h varies).

  LargeVector<std::uint8_t> thick(m, 0);
  {
    std::vector<std::atomic<std::uint8_t>> marks(m);
    ParallelFor(0, m, [&](std::size_t i) {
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
  clock.Done("thick boundary");

  // Connected components of the thick boundary: i and j are connected when
  // |x_i - x_j| <= r_cc h_i (thesis 3.4.2), union-find over the edges
  // gathered in parallel from each particle's own r_cc h_i ball (ghosted,
  // KernelInput::Merge joins them with the other ranks').
  tbb::enumerable_thread_specific<std::vector<std::pair<Index, Index>>> edges;
  ParallelFor(0, t, [&](std::size_t a) {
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
  // Numbered in the grid's order: independent of the input order.
  std::vector<std::int32_t> label = sets.Labels();
  out.Components = label.empty() ? 0 : std::size_t(*std::max_element(label.begin(), label.end()) + 1);
  if (in.Merge)
  {
    label = MergedLabels(*in.Merge, label, thickList, valid, grid, in, out.Components);
  }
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
  // the kernels).
  LargeVector<double> moved(3 * t, 0.0);
  LargeVector<std::uint32_t> neighbors(t, 0);
  ParallelFor(0, t, [&](std::size_t a) {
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
  // Smoothed positions: moved for thick particles, x for inner ones.
  auto smoothed = [&](Index j) { return thick[j] ? At(moved, std::size_t(local[j])) : At(x, j); };
  clock.Done("smoothing");

  // Kernel scaling k_s(h) from a sample of the inner particles with full
  // neighbourhoods, chosen by a hash of each one's data: the same sample
  // whatever the order of the particles and however ranks split them.
  // Ghosted, each rank samples its own and all are gathered, so every rank
  // fits the same curve.
  std::vector<Index> innerList;
  for (std::size_t k = 0; k < m; ++k)
  {
    if (!thick[k] && own(valid[k]))
    {
      innerList.push_back(Index(k));
    }
  }
  std::vector<std::uint64_t> innerCount{ innerList.size() };
  if (ghosted)
  {
    ranks.Sum(innerCount);
  }
  innerList = SampledInner(innerList, innerCount[0], s.ScalingSamples, x, h.data());
  const std::size_t samples = innerList.size();
  std::vector<double> sampled(2 * samples, 0.0); // h, k_s
  ParallelFor(0, samples, [&](std::size_t a) {
    const Index i = innerList[a];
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
  if (ghosted)
  {
    sampled = GatheredBlocks(sampled, ranks);
  }
  // In (h, k_s) order: the fit's sums then do not depend on who sampled what.
  std::vector<std::pair<double, double>> pairs(sampled.size() / 2);
  for (std::size_t a = 0; a < pairs.size(); ++a)
  {
    pairs[a] = { sampled[2 * a], sampled[2 * a + 1] };
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<double> sampleH(pairs.size()), sampleKs(pairs.size());
  for (std::size_t a = 0; a < pairs.size(); ++a)
  {
    sampleH[a] = pairs[a].first;
    sampleKs[a] = pairs[a].second;
  }
  out.Scaling.Fit(sampleH, sampleKs, s.ScalingBuckets, s.ScalingDegree);
  clock.Done("kernel scaling");

  // Anisotropic kernels: weighted PCA on smoothed positions (neighbours as
  // found on the unsmoothed ones, as the thesis reuses its cache), or the
  // velocity-stretched ellipsoid of isolated particles.
  LargeVector<double> shapes(ShapeStride * t, 0.0);
  ParallelFor(0, t, [&](std::size_t a) {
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
    // Ghosts' kernels near the outer edge of the ghost layer may be off:
    // the classes (and so the grids and the order of the sums) are those
    // of the own kernels of all ranks, as on one rank.
    if (!ghosted || own(valid[thickList[a]]))
    {
      maxAxis = std::max(maxAxis, longestAxis(a));
      minAxis = std::min(minAxis, longestAxis(a));
    }
  }
  if (ghosted)
  {
    maxAxis = ranks.Max(maxAxis);
    minAxis = ranks.Min(minAxis);
  }
  out.MaxSemiAxis = maxAxis;
  ParallelFor(0, t, [&](std::size_t a) {
    const Eigen::Map<const RowMat3> rotation(&shapes[ShapeStride * a]);
    const Eigen::Map<const Vec3> axes(&shapes[ShapeStride * a + 9]);
    g[a] = rotation * axes.cwiseInverse().asDiagonal() * rotation.transpose();
    detG[a] = 1.0 / axes.prod();
  });
  const int classes = maxAxis > 0.0 ? 1 + int(std::floor(2.0 * std::log2(maxAxis / minAxis))) : 0;
  std::vector<std::vector<Index>> members(std::size_t(std::max(classes, 0)));
  for (std::size_t a = 0; a < t; ++a)
  {
    const int c = std::clamp(int(std::floor(2.0 * std::log2(longestAxis(a) / minAxis))), 0, classes - 1);
    members[std::size_t(c)].push_back(Index(a));
  }
  LargeVector<double> rho(t, 0.0);
  LargeVector<double> classXYZ;
  for (int c = 0; c < classes; ++c)
  {
    const auto& list = members[std::size_t(c)];
    // The class's reach and grid corner over the own kernels of all ranks.
    std::array<double, 3> corner{ 0.0, 0.0, 0.0 };
    const double reach = ClassReach(list, longestAxis, moved, ghosted ? &ranks : nullptr,
      [&](Index b) { return !ghosted || own(valid[thickList[b]]); }, corner);
    if (list.empty() || !(reach > 0.0))
    {
      continue; // no kernel here, or ghosts only: none reaches an own particle
    }
    classXYZ.resize(3 * list.size());
    for (std::size_t k = 0; k < list.size(); ++k)
    {
      std::copy_n(&moved[3 * list[k]], 3, &classXYZ[3 * k]);
    }
    HashGrid<double> kernelGrid;
    kernelGrid.Build(classXYZ.data(), list.size(), reach, corner);
    ParallelFor(0, t, [&](std::size_t a) {
      if (ghosted && !own(valid[thickList[a]]))
      {
        return; // a ghost's density is its own rank's to compute
      }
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
      results.PreprocessedBy[r] = std::int32_t(ranks.GetRank());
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
  std::vector<std::uint64_t> counts{ 0, 0, 0, 0 }; // kernels, inner, isolated, skipped
  for (std::size_t k = 0; k < m; ++k)
  {
    if (!ghosted || own(valid[k]))
    {
      counts[thick[k] ? 0 : 1] += 1;
      counts[2] += thick[k] && shapes[ShapeStride * std::size_t(local[k]) + 12] != 0.0;
    }
  }
  counts[3] = out.Skipped;
  if (ghosted)
  {
    ranks.Sum(counts);
  }
  out.Kernels = counts[0];
  out.Inner = counts[1];
  out.IsolatedKernels = counts[2];
  out.Skipped = counts[3];
  clock.Done("output");
  return out;
}

} // namespace raysuite
