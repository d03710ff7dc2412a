// SPDX-License-Identifier: BSD-3-Clause
#include "vtkGhostedParticleKernels.h"

#include "vtkControllerAllToAll.h"
#include "vtkControllerRankReduction.h"
#include "vtkGhostComponentMerge.h"

#include "vtkMultiProcessController.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace
{
// A particle on the move: x y z h kind vx vy vz, then where it came from.
constexpr std::size_t RowFields = 10;
enum RowField : std::size_t
{
  Kind = 4,
  Velocity = 5,
  OriginRank = 8,
  OriginRow = 9
};
// A result on its way back: the output row, then the values.
constexpr std::size_t ResultFields = 1 + 1 + 1 + 3 + 9 + 3 + 4 + 3 + 1 + 1 + 1 + 1;

using Box = raysuite::SpatialPartition::Box;

/// The particles of this rank in their own box, and where they came from.
struct Held
{
  std::vector<double> Rows; ///< RowFields per particle: own ones, then ghosts (freed by Run)
  std::vector<double> Origins; ///< origin rank and row of each own particle (set by Run)
  std::size_t Own = 0;
  std::vector<std::vector<std::size_t>> Lent; ///< own particles sent to each rank as ghosts
  std::vector<std::size_t> GhostOffsets;      ///< per source rank, into the particles
};

/// Lower and upper corners of all ranks' particles.
Box GlobalBounds(const raysuite::RankReduction& ranks, const std::vector<double>& xyz)
{
  Box b;
  for (int a = 0; a < 3; ++a)
  {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t k = 0; k < xyz.size(); k += 3)
    {
      lo = std::min(lo, xyz[k + std::size_t(a)]);
      hi = std::max(hi, xyz[k + std::size_t(a)]);
    }
    b[std::size_t(2 * a)] = ranks.Min(lo);
    b[std::size_t(2 * a + 1)] = ranks.Max(hi);
  }
  return b;
}

/// This rank's particles moved to the ranks whose boxes hold them: returns
/// the particles in this rank's box (its own that stay, then the others').
std::vector<double> Redistributed(vtkMultiProcessController* controller,
  const vtkGhostedParticleKernels::Particles& p, const raysuite::SpatialPartition& partition, std::uint64_t& moved)
{
  const int me = controller->GetLocalProcessId();
  auto out = std::vector<std::vector<double>>(std::size_t(partition.GetNumberOfDomains()));
  for (std::size_t k = 0; k < p.Count; ++k)
  {
    const double x[3] = { p.XYZ[3 * k], p.XYZ[3 * k + 1], p.XYZ[3 * k + 2] };
    int to = -1;
    partition.ForEachOverlapping(x, x, [&to](int d) { to = to < 0 ? d : to; }); // a face: the first box
    std::vector<double>& o = out[std::size_t(std::max(to, 0))];
    o.insert(o.end(), x, x + 3);
    o.push_back(p.H[k]);
    o.push_back(double(p.Kinds[k]));
    for (std::size_t a = 0; a < 3; ++a)
    {
      o.push_back(p.Velocity ? p.Velocity[3 * k + a] : 0.0);
    }
    o.push_back(double(me));
    o.push_back(double(p.Rows[k]));
  }
  std::vector<int> offsets;
  const std::vector<double> others = vtkControllerAllToAll::Exchange(controller, out, offsets, moved);
  std::vector<double> mine = std::move(out[std::size_t(me)]);
  mine.insert(mine.end(), others.begin(), others.end());
  return mine;
}

double DistanceToBox(const double* p, const Box& b)
{
  double d2 = 0.0;
  for (std::size_t a = 0; a < 3; ++a)
  {
    const double d = std::max({ b[2 * a] - p[a], 0.0, p[a] - b[2 * a + 1] });
    d2 += d * d;
  }
  return std::sqrt(d2);
}

/// own: this rank's particles in its box; appends the other ranks'
/// particles within width of this rank's box as ghosts.
Held WithGhosts(vtkMultiProcessController* controller, const std::vector<double>& own,
  const raysuite::SpatialPartition& partition, double width, std::uint64_t& moved)
{
  const int ranks = partition.GetNumberOfDomains(), me = controller->GetLocalProcessId();
  Held held;
  held.Own = own.size() / RowFields;
  held.Lent.resize(std::size_t(ranks));
  auto out = std::vector<std::vector<double>>(std::size_t(ranks));
  for (std::size_t k = 0; k < held.Own; ++k)
  {
    const double* r = &own[RowFields * k];
    for (int d = 0; d < ranks; ++d)
    {
      if (d != me && DistanceToBox(r, partition.GetBox(d)) <= width)
      {
        out[std::size_t(d)].insert(out[std::size_t(d)].end(), r, r + RowFields);
        held.Lent[std::size_t(d)].push_back(k);
      }
    }
  }
  std::vector<int> offsets;
  const std::vector<double> ghosts = vtkControllerAllToAll::Exchange(controller, out, offsets, moved);
  held.Rows.reserve(own.size() + ghosts.size());
  held.Rows = own;
  held.Rows.insert(held.Rows.end(), ghosts.begin(), ghosts.end());
  for (const int o : offsets)
  {
    held.GhostOffsets.push_back(held.Own + std::size_t(o) / RowFields);
  }
  return held;
}

/// The core's results for this rank's own particles, RowFields-free.
struct LocalResults
{
  explicit LocalResults(std::size_t n)
    : Role(n), Component(n), PreprocessedBy(n), Smoothed(3 * n), G(9 * n), Stretch(3 * n), Rotation(4 * n),
      Extent(3 * n), Density(n), Coefficient(n), InnerRadius(n)
  {
  }
  std::vector<raysuite::KernelRole> Role;
  std::vector<std::int32_t> Component, PreprocessedBy;
  std::vector<double> Smoothed, G, Stretch, Rotation, Extent, Density, Coefficient, InnerRadius;

  raysuite::KernelArrays Arrays(const std::int64_t* rows)
  {
    raysuite::KernelArrays a;
    a.Row = rows;
    a.Role = this->Role.data();
    a.Component = this->Component.data();
    a.PreprocessedBy = this->PreprocessedBy.data();
    a.Smoothed = this->Smoothed.data();
    a.G = this->G.data();
    a.Stretch = this->Stretch.data();
    a.Rotation = this->Rotation.data();
    a.Extent = this->Extent.data();
    a.Density = this->Density.data();
    a.Coefficient = this->Coefficient.data();
    a.InnerRadius = this->InnerRadius.data();
    return a;
  }
};

/// The ghosted core over what this rank holds.
raysuite::KernelSummary Run(Held& held, bool velocity, const raysuite::KernelSettings& settings,
  double cellSize, const Box& bounds, const vtkGhostComponentMerge& merge, const raysuite::RankReduction& ranks,
  LocalResults& results)
{
  const std::size_t n = held.Rows.size() / RowFields;
  std::vector<double> xyz(3 * n), h(n), v(velocity ? 3 * n : 0);
  std::vector<raysuite::BoundaryKind> kinds(n);
  std::vector<std::int64_t> rows(n, -1);
  for (std::size_t k = 0; k < n; ++k)
  {
    const double* r = &held.Rows[RowFields * k];
    std::copy_n(r, 3, &xyz[3 * k]);
    h[k] = r[3];
    kinds[k] = raysuite::BoundaryKind(int(r[Kind]));
    if (velocity)
    {
      std::copy_n(r + Velocity, 3, &v[3 * k]);
    }
    rows[k] = k < held.Own ? std::int64_t(k) : -1;
  }
  // Only where its own particles came from is needed past here.
  held.Origins.resize(2 * held.Own);
  for (std::size_t k = 0; k < held.Own; ++k)
  {
    held.Origins[2 * k] = held.Rows[RowFields * k + OriginRank];
    held.Origins[2 * k + 1] = held.Rows[RowFields * k + OriginRow];
  }
  std::vector<double>().swap(held.Rows);
  const double origin[3] = { bounds[0], bounds[2], bounds[4] };
  raysuite::KernelInput in;
  in.Count = n;
  in.XYZ = xyz.data();
  in.H = h.data();
  in.Kinds = kinds.data();
  in.Velocity = velocity ? raysuite::RealInput(v.data()) : raysuite::RealInput();
  in.Owned = held.Own;
  in.CellSize = cellSize;
  in.GridOrigin = origin;
  in.Merge = &merge;
  return raysuite::AnisotropicKernels::Compute(in, settings, results.Arrays(rows.data()), ranks);
}

/// One result record (see ResultFields) into results' row.
void Write(const double* r, const raysuite::KernelArrays& results)
{
  const std::size_t row = std::size_t(r[0]);
  if (results.Role)
  {
    results.Role[row] = raysuite::KernelRole(int(r[1]));
  }
  if (results.Component)
  {
    results.Component[row] = std::int32_t(r[2]);
  }
  results.Smoothed.Put(3, row, r + 3);
  results.G.Put(9, row, r + 6);
  results.Stretch.Put(3, row, r + 15);
  results.Rotation.Put(4, row, r + 18);
  results.Extent.Put(3, row, r + 22);
  results.Density.Put(1, row, r + 25);
  results.Coefficient.Put(1, row, r + 26);
  results.InnerRadius.Put(1, row, r + 27);
  if (results.PreprocessedBy)
  {
    results.PreprocessedBy[row] = std::int32_t(r[28]);
  }
}

/// Sends each own particle's results back to the rank and output row it
/// came from, and writes the ones that come here into results.
void SendBack(vtkMultiProcessController* controller, const Held& held, const LocalResults& local,
  const raysuite::KernelArrays& results, std::uint64_t& moved)
{
  const int me = controller->GetLocalProcessId();
  auto out = std::vector<std::vector<double>>(std::size_t(controller->GetNumberOfProcesses()));
  for (std::size_t k = 0; k < held.Own; ++k)
  {
    std::vector<double>& o = out[std::size_t(held.Origins[2 * k])];
    const bool kernel = local.Role[k] == raysuite::KernelRole::Kernel;
    o.push_back(held.Origins[2 * k + 1]);
    o.push_back(double(local.Role[k]));
    o.push_back(double(local.Component[k]));
    o.insert(o.end(), &local.Smoothed[3 * k], &local.Smoothed[3 * k] + 3);
    o.insert(o.end(), &local.G[9 * k], &local.G[9 * k] + 9);
    o.insert(o.end(), &local.Stretch[3 * k], &local.Stretch[3 * k] + 3);
    o.insert(o.end(), &local.Rotation[4 * k], &local.Rotation[4 * k] + 4);
    o.insert(o.end(), &local.Extent[3 * k], &local.Extent[3 * k] + 3);
    o.push_back(local.Density[k]);
    o.push_back(local.Coefficient[k]);
    o.push_back(local.InnerRadius[k]);
    o.push_back(kernel ? double(me) : -1.0); // who shaped it
    if (std::size_t(held.Origins[2 * k]) == std::size_t(me))
    {
      Write(&o[o.size() - ResultFields], results); // stays: no buffer kept
      o.resize(o.size() - ResultFields);
    }
  }
  std::vector<int> offsets;
  const std::vector<double> back = vtkControllerAllToAll::Exchange(controller, out, offsets, moved);
  for (std::size_t k = 0; k < back.size(); k += ResultFields)
  {
    Write(&back[k], results);
  }
}
} // namespace

raysuite::KernelSummary vtkGhostedParticleKernels::Compute(vtkMultiProcessController* controller,
  const Particles& particles, bool velocity, const raysuite::KernelSettings& settings,
  const raysuite::KernelArrays& results, Traffic& traffic)
{
  const vtkControllerRankReduction ranks(controller);
  std::vector<double> positions(3 * particles.Count);
  for (std::size_t k = 0; k < 3 * particles.Count; ++k)
  {
    positions[k] = particles.XYZ[k];
  }
  const Box bounds = GlobalBounds(ranks, positions);
  // The common grid: all ranks' average h, from the corner of all particles.
  double hSum = 0.0, hMax = 0.0;
  for (std::size_t k = 0; k < particles.Count; ++k)
  {
    hSum += particles.H[k];
    hMax = std::max(hMax, particles.H[k]);
  }
  std::vector<std::uint64_t> count{ particles.Count };
  ranks.Sum(count);
  double hTotal = 0.0;
  controller->AllReduce(&hSum, &hTotal, 1, vtkCommunicator::SUM_OP);
  const double cellSize = count[0] ? hTotal / double(count[0]) : 1.0;
  hMax = ranks.Max(hMax);
  const raysuite::SpatialPartition partition =
    raysuite::SpatialPartition::Build(positions.data(), particles.Count, bounds, ranks.GetNumberOfRanks(), ranks);
  std::vector<double>().swap(positions);
  const std::vector<double> own = Redistributed(controller, particles, partition, traffic.BytesMoved);

  // First with kernels reaching 2 h_max (the dam break's reach 1.8 h), again
  // wider if they reach further (collective: MaxSemiAxis is every rank's).
  double width = raysuite::KernelInput::GhostWidth(settings, hMax, 2.0 * hMax);
  for (traffic.Rounds = 1;; ++traffic.Rounds)
  {
    Held held = WithGhosts(controller, own, partition, width, traffic.BytesMoved);
    const std::size_t ghosts = held.Rows.size() / RowFields - held.Own;
    const vtkGhostComponentMerge merge(controller, held.Lent, held.GhostOffsets);
    LocalResults local(held.Own);
    raysuite::KernelSummary summary = Run(held, velocity, settings, cellSize, bounds, merge, ranks, local);
    const double needed = raysuite::KernelInput::GhostWidth(settings, hMax, summary.MaxSemiAxis);
    if (needed > width && traffic.Rounds == 1)
    {
      width = needed;
      continue;
    }
    traffic.Own = held.Own;
    traffic.Ghosts = ghosts;
    traffic.GhostWidth = width;
    SendBack(controller, held, local, results, traffic.BytesMoved);
    return summary;
  }
}
