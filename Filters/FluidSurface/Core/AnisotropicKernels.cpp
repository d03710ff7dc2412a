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
#include <cstring>
#include <limits>
#include <numeric>
#include <tuple>
#include <utility>

namespace raysuite::fluid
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
  std::copy(
    mine.begin(), mine.end(), all.begin() + std::ptrdiff_t(offsets[std::size_t(ranks.GetRank())]));
  ranks.AllGatherBlocks(all.data(), offsets);
  return all;
}

/// A density class's query reach (its longest semi-axis) and the lower
/// corner of its kernels' grid, over the members `counted` selects, reduced
/// over ranks when given (collective then, also for an empty list). 0: no
/// counted member anywhere.
template <typename Axis, typename Counted>
double ClassReach(const std::vector<HashGrid<double>::Index>& list, Axis longestAxis,
  const LargeVector<double>& moved, const RankReduction* ranks, Counted counted,
  std::array<double, 3>& corner)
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
std::vector<std::int32_t> MergedLabels(const ComponentMerge& merge,
  const std::vector<std::int32_t>& label, const LargeVector<HashGrid<double>::Index>& thickList,
  const LargeVector<HashGrid<double>::Index>& valid, const HashGrid<double>& grid,
  const KernelInput& in, std::size_t& components)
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
    [&](const tbb::blocked_range<std::size_t>& r)
    {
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

namespace
{
/// What every phase needs to know about the run: the input, the settings,
/// the ranks and whether this rank holds ghosts.
struct RunContext
{
  const KernelInput& In;
  const KernelSettings& S;
  const RankReduction& Ranks;
  bool Ghosted = false;

  /// Input particle i is this rank's own (always true when not ghosted).
  bool Own(std::size_t i) const { return i < this->In.Owned; }
};

/// The valid particles renumbered in the neighbour grid's cell order:
/// particle k is the k-th in the grid, so the neighbours a query visits are
/// also neighbours in every per-particle array.
struct SortedParticles
{
  HashGrid<double> Grid;
  LargeVector<Index> Valid; ///< k -> input index
  LargeVector<double> H;
  LargeVector<BoundaryKind> Kind;
  const double* X = nullptr; ///< the grid's sorted positions, 3 per particle

  std::size_t Size() const { return this->Valid.size(); }
  Vec3 Velocity(const KernelInput& in, std::size_t k) const
  {
    const std::size_t i = this->Valid[k];
    return in.Velocity ? Vec3(in.Velocity[3 * i], in.Velocity[3 * i + 1], in.Velocity[3 * i + 2])
                       : Vec3::Zero();
  }
};

/// Input indices of the particles with a finite position, h and velocity;
/// the others' rows are cleared (skipped particles are left out, counted).
LargeVector<Index> ValidParticles(const KernelInput& in, const KernelArrays& results)
{
  LargeVector<Index> valid;
  for (std::size_t i = 0; i < in.Count; ++i)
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
    else if (!results.Row || results.Row[i] >= 0)
    {
      results.Clear(results.Row ? std::size_t(results.Row[i]) : i);
    }
  }
  return valid;
}

/// Builds the neighbour grid over the valid particles and renumbers them in
/// its order. Within a cell particles are ordered by their data (position,
/// h, kind, velocity): the whole computation, and so every bit of its
/// result, is then independent of the input order (and of how ranks split
/// it).
void SortIntoGrid(const KernelInput& in, LargeVector<Index>&& valid, SortedParticles& p)
{
  const std::size_t m = valid.size();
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
  const double cell = in.CellSize > 0.0 ? in.CellSize : hSum / double(m);
  if (in.GridOrigin)
  {
    p.Grid.Build(compact.data(), m, cell, { in.GridOrigin[0], in.GridOrigin[1], in.GridOrigin[2] });
  }
  else
  {
    p.Grid.Build(compact.data(), m, cell);
  }
  // Positions first: the rest of the data is read only for coincident points.
  auto less = [&](Index a, Index b)
  {
    for (int c = 0; c < 3; ++c)
    {
      if (compact[3 * a + c] != compact[3 * b + c])
      {
        return compact[3 * a + c] < compact[3 * b + c];
      }
    }
    const std::size_t i = valid[a], j = valid[b];
    auto velocity = [&in](std::size_t q, int c)
    { return in.Velocity ? in.Velocity[3 * q + c] : 0.0; };
    return std::make_tuple(
             in.H[i], int(in.Kinds[i]), velocity(i, 0), velocity(i, 1), velocity(i, 2)) <
      std::make_tuple(in.H[j], int(in.Kinds[j]), velocity(j, 0), velocity(j, 1), velocity(j, 2));
  };
  const std::vector<Index> order = p.Grid.AdoptSortedOrder(less);
  p.Valid.resize(m);
  for (std::size_t k = 0; k < m; ++k)
  {
    p.Valid[k] = valid[order[k]];
  }
  // Positions come from the grid's sorted copy (no copy of our own);
  // velocities are read from the input where an isolated kernel needs one.
  p.X = p.Grid.GetSortedPoints();
  p.H.resize(m);
  p.Kind.resize(m);
  ParallelFor(0, m,
    [&](std::size_t k)
    {
      const std::size_t i = p.Valid[k];
      p.H[k] = in.H[i];
      p.Kind[k] = in.Kinds[i];
    });
}

/// The thick boundary: particles within r_b h_i of a boundary (free
/// surface, wall or isolated) particle i, and their numbering.
struct ThickBoundary
{
  LargeVector<std::uint8_t> Thick; ///< per particle: 1 when in it
  LargeVector<Index> List;         ///< a -> particle
  LargeVector<std::int32_t> Local; ///< particle -> a, or -1

  std::size_t Size() const { return this->List.size(); }
};

/// Each boundary particle marks its own r_b h_i ball (relaxed atomic stores
/// of the same value: no race, and no query wider than needed when h
/// varies).
ThickBoundary MarkThickBoundary(const SortedParticles& p, const KernelSettings& s)
{
  const std::size_t m = p.Size();
  ThickBoundary tb;
  tb.Thick.assign(m, 0);
  {
    std::vector<std::atomic<std::uint8_t>> marks(m);
    ParallelFor(0, m,
      [&](std::size_t i)
      {
        if (p.Kind[i] != BoundaryKind::Inner)
        {
          p.Grid.ForEachInRadius(&p.X[3 * i], s.ThickBoundaryRadius * p.H[i],
            [&](Index j, double) { marks[j].store(1, std::memory_order_relaxed); });
        }
      });
    for (std::size_t k = 0; k < m; ++k)
    {
      tb.Thick[k] = marks[k].load(std::memory_order_relaxed);
    }
  }
  tb.Local.assign(m, -1);
  for (std::size_t k = 0; k < m; ++k)
  {
    if (tb.Thick[k])
    {
      tb.Local[k] = std::int32_t(tb.List.size());
      tb.List.push_back(Index(k));
    }
  }
  return tb;
}

/// Connected components of the thick boundary (thesis 3.4.2): i and j are
/// connected when |x_i - x_j| <= r_cc h_i; union-find over the edges
/// gathered in parallel from each particle's own r_cc h_i ball, numbered in
/// the grid's order (independent of the input order). Ghosted,
/// KernelInput::Merge joins them with the other ranks'. Returns the label
/// per particle (-1 for inner ones); `components` becomes their count.
LargeVector<std::int32_t> LabelComponents(
  const RunContext& run, const SortedParticles& p, const ThickBoundary& tb, std::size_t& components)
{
  tbb::enumerable_thread_specific<std::vector<std::pair<Index, Index>>> edges;
  ParallelFor(0, tb.Size(),
    [&](std::size_t a)
    {
      const Index i = tb.List[a];
      auto& mine = edges.local();
      p.Grid.ForEachInRadius(&p.X[3 * i], run.S.ComponentRadius * p.H[i],
        [&](Index j, double d2)
        {
          // A pair within both radii is kept once, from its lower index.
          const double rj = run.S.ComponentRadius * p.H[j];
          if (tb.Thick[j] && (j > i || (j < i && d2 > rj * rj)))
          {
            mine.emplace_back(Index(a), Index(tb.Local[j]));
          }
        });
    });
  UnionFind sets(tb.Size());
  for (const auto& mine : edges)
  {
    for (const auto& [a, b] : mine)
    {
      sets.Union(a, b);
    }
  }
  std::vector<std::int32_t> label = sets.Labels();
  components = label.empty() ? 0 : std::size_t(*std::max_element(label.begin(), label.end()) + 1);
  if (run.In.Merge)
  {
    label = MergedLabels(*run.In.Merge, label, tb.List, p.Valid, p.Grid, run.In, components);
  }
  LargeVector<std::int32_t> component(p.Size(), -1);
  for (std::size_t a = 0; a < tb.Size(); ++a)
  {
    component[tb.List[a]] = label[a];
  }
  return component;
}

/// Neighbour j counts for i when inner (inner particles belong to every
/// component, thesis 3.4.2) or in i's component; the labels are -1 exactly
/// for inner particles, so one array answers.
struct SameComponent
{
  const LargeVector<std::int32_t>& Component;
  bool operator()(Index i, Index j) const
  {
    return this->Component[j] < 0 || this->Component[j] == this->Component[i];
  }
};

/// One Laplacian smoothing pass (eq. 3.4, 3.5) over the thick particles.
struct Smoothing
{
  LargeVector<double> Moved;            ///< smoothed position per thick particle a, 3 each
  LargeVector<std::uint32_t> Neighbors; ///< others within h_i, for the isolated test
};

Smoothing SmoothThickBoundary(const SortedParticles& p, const ThickBoundary& tb,
  const SameComponent& same, const KernelSettings& s)
{
  const std::size_t t = tb.Size();
  Smoothing out;
  out.Moved.assign(3 * t, 0.0);
  out.Neighbors.assign(t, 0);
  ParallelFor(0, t,
    [&](std::size_t a)
    {
      const Index i = tb.List[a];
      const double rs = s.SmoothingRadius * p.H[i];
      double sw = 0.0;
      Vec3 sum = Vec3::Zero();
      const Vec3 xi = At(p.X, i);
      std::uint32_t count = 0;
      p.Grid.ForEachInRadius(&p.X[3 * i], rs,
        [&](Index j, double d2)
        {
          const double d = std::sqrt(d2);
          count += (j != i && d <= p.H[i]);
          if (d < rs && same(i, j))
          {
            const double q = d / rs;
            const double w = 1.0 - q * q * q;
            sw += w;
            sum += w * (At(p.X, j) - xi);
          }
        });
      out.Neighbors[a] = count;
      const double lambda = count < s.FewNeighbors ? s.LambdaFewNeighbors : s.Lambda;
      const Vec3 moved = xi + lambda * sum / sw; // sw >= 1: the particle itself
      std::copy_n(moved.data(), 3, &out.Moved[3 * a]);
    });
  return out;
}

/// Kernel scaling k_s(h) (thesis 3.4.2) from a sample of the inner
/// particles with full neighbourhoods, chosen by a hash of each one's data:
/// the same sample whatever the order of the particles and however ranks
/// split them. Ghosted, each rank samples its own and all are gathered, so
/// every rank fits the same curve.
KernelScalingFit FitKernelScaling(
  const RunContext& run, const SortedParticles& p, const ThickBoundary& tb)
{
  std::vector<Index> innerList;
  for (std::size_t k = 0; k < p.Size(); ++k)
  {
    if (!tb.Thick[k] && run.Own(p.Valid[k]))
    {
      innerList.push_back(Index(k));
    }
  }
  std::vector<std::uint64_t> innerCount{ innerList.size() };
  if (run.Ghosted)
  {
    run.Ranks.Sum(innerCount);
  }
  innerList = SampledInner(innerList, innerCount[0], run.S.ScalingSamples, p.X, p.H.data());
  const std::size_t samples = innerList.size();
  std::vector<double> sampled(2 * samples, 0.0); // h, k_s
  ParallelFor(0, samples,
    [&](std::size_t a)
    {
      const Index i = innerList[a];
      WeightedMoments moments;
      const Vec3 xi = At(p.X, i);
      p.Grid.ForEachInRadius(&p.X[3 * i], p.H[i],
        [&](Index j, double d2)
        {
          const double q = std::sqrt(d2) / p.H[i];
          moments.Add(At(p.X, j) - xi, 1.0 - q * q * q);
        });
      sampled[2 * a] = p.H[i];
      if (moments.Count > run.S.FewNeighbors) // the particle itself is counted
      {
        const double det = moments.Covariance().determinant();
        sampled[2 * a + 1] = det > 0.0 ? std::cbrt(1.0 / det) : 0.0;
      }
    });
  if (run.Ghosted)
  {
    sampled = GatheredBlocks(sampled, run.Ranks);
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
  KernelScalingFit fit;
  fit.Fit(sampleH, sampleKs, run.S.ScalingBuckets, run.S.ScalingDegree);
  return fit;
}

/// The shape of every thick particle (ShapeStride values each): weighted
/// PCA on smoothed positions (neighbours as found on the unsmoothed ones,
/// as the thesis reuses its cache), or the velocity-stretched ellipsoid of
/// isolated particles.
LargeVector<double> ShapeKernels(const RunContext& run, const SortedParticles& p,
  const ThickBoundary& tb, const SameComponent& same, const Smoothing& smoothing,
  const KernelScalingFit& scaling)
{
  const KernelSettings& s = run.S;
  // Smoothed positions of every particle (moved for thick ones, x for inner
  // ones) in grid order, read straight in the neighbour loop below; freed
  // before the densities, which need more.
  LargeVector<double> smoothed(3 * p.Size());
  ParallelFor(0, p.Size(),
    [&](std::size_t j)
    {
      const double* from =
        tb.Thick[j] ? &smoothing.Moved[3 * std::size_t(tb.Local[j])] : &p.X[3 * j];
      std::copy_n(from, 3, &smoothed[3 * j]);
    });
  LargeVector<double> shapes(ShapeStride * tb.Size(), 0.0);
  ParallelFor(0, tb.Size(),
    [&](std::size_t a)
    {
      const Index i = tb.List[a];
      const double hi = p.H[i];
      Ellipsoid e;
      bool pca = smoothing.Neighbors[a] >= s.FewNeighbors;
      if (pca)
      {
        WeightedMoments moments;
        const Vec3 si = At(smoothing.Moved, a);
        p.Grid.ForEachInRadius(&p.X[3 * i], hi,
          [&](Index j, double)
          {
            const Vec3 y = At(smoothed, j) - si;
            const double q = y.norm() / hi;
            if (q < 1.0 && same(i, j))
            {
              moments.Add(y, 1.0 - q * q * q);
            }
          });
        pca = PcaEllipsoid(moments.Covariance(), hi, scaling.Evaluate(hi), s.AnisotropyRatio, e);
      }
      if (!pca)
      {
        e = IsolatedEllipsoid(p.Velocity(run.In, i), hi, s);
      }
      double* out = &shapes[ShapeStride * a];
      Eigen::Map<RowMat3> rotation(out);
      Eigen::Map<Vec3> axes(out + 9);
      rotation = e.R;
      axes = e.A;
      out[12] = pca ? 0.0 : 1.0;
    });
  return shapes;
}

/// Longest semi-axis of thick particle a.
double LongestAxis(const LargeVector<double>& shapes, std::size_t a)
{
  return shapes[ShapeStride * a + 9];
}

/// G, det G, the longest semi-axis and the density rho (eq. 3.2) per thick
/// particle: all the densities need of the shapes, so that the shapes can
/// go before the densities' grids are built.
struct Densities
{
  LargeVector<Mat3> G;
  LargeVector<double> DetG, Longest, Rho;
  double MaxAxis = 0.0; ///< longest semi-axis of any own kernel, over ranks
};

/// G = R diag(1 / a) R^T, det G and the longest semi-axis from each shape.
Densities KernelMatrices(const LargeVector<double>& shapes, std::size_t t)
{
  Densities d;
  d.G.resize(t);
  d.DetG.resize(t);
  d.Longest.resize(t);
  ParallelFor(0, t,
    [&](std::size_t a)
    {
      const Eigen::Map<const RowMat3> rotation(&shapes[ShapeStride * a]);
      const Eigen::Map<const Vec3> axes(&shapes[ShapeStride * a + 9]);
      d.G[a] = rotation * axes.cwiseInverse().asDiagonal() * rotation.transpose();
      d.DetG[a] = 1.0 / axes.prod();
      d.Longest[a] = LongestAxis(shapes, a);
    });
  return d;
}

/// rho_i sums the kernels j whose ellipsoid reaches the smoothed position of
/// i, so a query must reach as far as the longest semi-axis. Kernels are
/// split into classes of similar longest semi-axis (factor sqrt 2 apart),
/// each with its own grid and query radius: a few long splash kernels no
/// longer make every query visit (2.5 h)^3 worth of particles.
void ComputeDensities(const RunContext& run, const SortedParticles& p, const ThickBoundary& tb,
  const LargeVector<double>& moved, Densities& d)
{
  const std::size_t t = tb.Size();
  auto ownKernel = [&](Index a) { return !run.Ghosted || run.Own(p.Valid[tb.List[a]]); };
  double minAxis = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < t; ++a)
  {
    // Ghosts' kernels near the outer edge of the ghost layer may be off:
    // the classes (and so the grids and the order of the sums) are those
    // of the own kernels of all ranks, as on one rank.
    if (ownKernel(Index(a)))
    {
      d.MaxAxis = std::max(d.MaxAxis, d.Longest[a]);
      minAxis = std::min(minAxis, d.Longest[a]);
    }
  }
  if (run.Ghosted)
  {
    d.MaxAxis = run.Ranks.Max(d.MaxAxis);
    minAxis = run.Ranks.Min(minAxis);
  }
  // Kernels shorter than 1/16 of the longest share the lowest class: each
  // class costs every particle a query, and a few near-degenerate kernels
  // (semi-axes of 1e-3 h) made some 20 classes of a handful of members.
  minAxis = std::max(minAxis, d.MaxAxis / 16.0);
  const int classes =
    d.MaxAxis > 0.0 ? 1 + int(std::floor(2.0 * std::log2(d.MaxAxis / minAxis))) : 0;
  std::vector<std::vector<Index>> members(std::size_t(std::max(classes, 0)));
  for (std::size_t a = 0; a < t; ++a)
  {
    const int c =
      std::clamp(int(std::floor(2.0 * std::log2(d.Longest[a] / minAxis))), 0, classes - 1);
    members[std::size_t(c)].push_back(Index(a));
  }
  auto longestAxis = [&d](std::size_t a) { return d.Longest[a]; };
  d.Rho.assign(t, 0.0);
  LargeVector<double> classXYZ;
  for (int c = 0; c < classes; ++c)
  {
    const auto& list = members[std::size_t(c)];
    // The class's reach and grid corner over the own kernels of all ranks.
    std::array<double, 3> corner{ 0.0, 0.0, 0.0 };
    const double reach =
      ClassReach(list, longestAxis, moved, run.Ghosted ? &run.Ranks : nullptr, ownKernel, corner);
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
    ParallelFor(0, t,
      [&](std::size_t a)
      {
        if (!ownKernel(Index(a)))
        {
          return; // a ghost's density is its own rank's to compute
        }
        const Vec3 si = At(moved, a);
        double sum = 0.0;
        kernelGrid.ForEachInRadius(si.data(), reach,
          [&](Index k, double d2)
          {
            const Index b = list[k];
            const double longest = d.Longest[b];
            if (d2 < longest * longest) // else outside b's ellipsoid: P = 0
            {
              sum += d.DetG[b] * ReversedSmootherstep((d.G[b] * (si - At(classXYZ, k))).norm());
            }
          });
        d.Rho[a] += sum; // in total >= det(G_a): the particle itself at distance 0
      });
  }
}

/// What the output rows are made of before the densities.
struct ShapeResults
{
  const SortedParticles& P;
  const ThickBoundary& TB;
  const LargeVector<std::int32_t>& Component;
  const LargeVector<double>& Moved;
  const LargeVector<double>& Shapes;
};

/// Calls row(k, at) for each valid particle k with an output row `at` (in
/// parallel).
template <typename Row>
void ForEachRow(const SortedParticles& p, const KernelArrays& results, Row row)
{
  ParallelFor(0, p.Size(),
    [&](std::size_t k)
    {
      const std::size_t i = p.Valid[k];
      const std::int64_t at = results.Row ? results.Row[i] : std::int64_t(i);
      if (at >= 0)
      {
        row(k, std::size_t(at));
      }
    });
}

template <typename T>
void Set(T* array, std::size_t row, T value)
{
  if (array)
  {
    array[row] = value;
  }
}

/// Scatters all but the densities' results into the caller's rows: the
/// inner spheres' rows whole, the kernels' shapes (so that the shapes can
/// be freed before the densities).
void WriteShapeRows(const RunContext& run, const ShapeResults& r, const KernelArrays& results)
{
  const double zeros[9] = { 0, 0, 0, 0, 0, 0, 0, 0, 0 };
  const std::int32_t rank = std::int32_t(run.Ranks.GetRank());
  ForEachRow(r.P, results,
    [&](std::size_t k, std::size_t at)
    {
      if (!r.TB.Thick[k])
      {
        const double radius = run.S.InnerSphereScale * r.P.H[k];
        results.Smoothed.Put(3, at, &r.P.X[3 * k]);
        results.G.Put(9, at, zeros);
        results.Stretch.Put(3, at, zeros);
        results.Rotation.Put(4, at, zeros);
        results.Extent.Put(3, at, zeros);
        results.Density.Put(1, at, zeros);
        results.Coefficient.Put(1, at, zeros);
        results.InnerRadius.Put(1, at, &radius);
        Set(results.Role, at, KernelRole::InnerSphere);
        Set(results.Component, at, std::int32_t(-1));
        Set(results.PreprocessedBy, at, std::int32_t(-1));
        return;
      }
      const std::size_t a = std::size_t(r.TB.Local[k]);
      const double* shape = &r.Shapes[ShapeStride * a];
      const Eigen::Map<const RowMat3> rotation(shape);
      const Eigen::Map<const Vec3> axes(shape + 9);
      Set(results.Role, at, KernelRole::Kernel);
      Set(results.Component, at, r.Component[k]);
      Set(results.PreprocessedBy, at, rank);
      const Mat3 inverse = rotation * axes.asDiagonal() * rotation.transpose();
      const Vec3 extent(
        inverse.row(0).norm(), inverse.row(1).norm(), inverse.row(2).norm()); // eq. 3.11
      const Eigen::Quaterniond q{ Mat3(rotation) };
      const double wxyz[4] = { q.w(), q.x(), q.y(), q.z() };
      results.Smoothed.Put(3, at, &r.Moved[3 * a]);
      results.Stretch.Put(3, at, axes.data());
      results.Rotation.Put(4, at, wxyz);
      results.Extent.Put(3, at, extent.data());
      results.InnerRadius.Put(1, at, zeros);
    });
}

/// Scatters G, rho and det G / rho of the kernels into the caller's rows.
void WriteDensityRows(const SortedParticles& p, const ThickBoundary& tb, const Densities& d,
  const KernelArrays& results)
{
  ForEachRow(p, results,
    [&](std::size_t k, std::size_t at)
    {
      if (tb.Thick[k])
      {
        const std::size_t a = std::size_t(tb.Local[k]);
        const RowMat3 gRow = d.G[a];
        const double coefficient = d.DetG[a] / d.Rho[a];
        results.G.Put(9, at, gRow.data());
        results.Density.Put(1, at, &d.Rho[a]);
        results.Coefficient.Put(1, at, &coefficient);
      }
    });
}

/// Kernels, inner spheres and isolated kernels among the own particles,
/// summed over the ranks when ghosted (with the skipped ones).
void CountRoles(const RunContext& run, const ShapeResults& r, KernelSummary& out)
{
  std::vector<std::uint64_t> counts{ 0, 0, 0, 0 }; // kernels, inner, isolated, skipped
  for (std::size_t k = 0; k < r.P.Size(); ++k)
  {
    if (!run.Ghosted || run.Own(r.P.Valid[k]))
    {
      const bool thick = r.TB.Thick[k];
      counts[thick ? 0 : 1] += 1;
      counts[2] += thick && r.Shapes[ShapeStride * std::size_t(r.TB.Local[k]) + 12] != 0.0;
    }
  }
  counts[3] = out.Skipped;
  if (run.Ghosted)
  {
    run.Ranks.Sum(counts);
  }
  out.Kernels = counts[0];
  out.Inner = counts[1];
  out.IsolatedKernels = counts[2];
  out.Skipped = counts[3];
}
} // namespace

KernelSummary AnisotropicKernels::Compute(const KernelInput& in, const KernelSettings& s,
  const KernelArrays& results, const RankReduction& ranks)
{
  KernelSummary out;
  StepClock clock(out.StepSeconds);
  // Ghosted: this rank holds its own particles and ghosts around them and
  // works on all of them; ranks only reduce. Else it works on all it holds.
  const RunContext run{ in, s, ranks, in.Owned != KernelInput::AllOwned };

  LargeVector<Index> valid = ValidParticles(in, results);
  out.Skipped = in.Count - valid.size();
  if (valid.empty() &&
    !run.Ghosted) // a ghosted rank without particles still takes part in the reductions
  {
    return out;
  }
  SortedParticles p;
  SortIntoGrid(in, std::move(valid), p);
  clock.Done("search structure");

  const ThickBoundary tb = MarkThickBoundary(p, s);
  clock.Done("thick boundary");

  const LargeVector<std::int32_t> component = LabelComponents(run, p, tb, out.Components);
  const SameComponent same{ component };
  clock.Done("components");

  Smoothing smoothing = SmoothThickBoundary(p, tb, same, s);
  clock.Done("smoothing");

  out.Scaling = FitKernelScaling(run, p, tb);
  clock.Done("kernel scaling");

  LargeVector<double> shapes = ShapeKernels(run, p, tb, same, smoothing, out.Scaling);
  LargeVector<std::uint32_t>().swap(smoothing.Neighbors);
  Densities densities = KernelMatrices(shapes, tb.Size());
  clock.Done("kernels");

  // The shapes' rows first, then the shapes go: the rank's peak memory is
  // at the densities, which build a grid per class of kernels.
  const ShapeResults r{ p, tb, component, smoothing.Moved, shapes };
  WriteShapeRows(run, r, results);
  CountRoles(run, r, out);
  LargeVector<double>().swap(shapes);
  clock.Done("kernel rows");

  ComputeDensities(run, p, tb, smoothing.Moved, densities);
  out.MaxSemiAxis = densities.MaxAxis;
  clock.Done("densities");

  WriteDensityRows(p, tb, densities, results);
  clock.Done("output");
  return out;
}

} // namespace raysuite::fluid
