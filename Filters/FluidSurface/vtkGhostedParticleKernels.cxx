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
// A result on its way back: the output row, role, component, the real
// arrays below, and the rank that shaped it.
struct RealField
{
  std::size_t Offset, Width;
  raysuite::RealOutput raysuite::KernelArrays::*Array;
};
constexpr RealField RealFields[] = { { 3, 3, &raysuite::KernelArrays::Smoothed },
  { 6, 9, &raysuite::KernelArrays::G }, { 15, 3, &raysuite::KernelArrays::Stretch },
  { 18, 4, &raysuite::KernelArrays::Rotation }, { 22, 3, &raysuite::KernelArrays::Extent },
  { 25, 1, &raysuite::KernelArrays::Density }, { 26, 1, &raysuite::KernelArrays::Coefficient },
  { 27, 1, &raysuite::KernelArrays::InnerRadius } };
constexpr std::size_t ShapedBy = 28;
constexpr std::size_t ResultFields = 29;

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

/// Where the core writes each own particle's results: its output row when
/// it came from this rank, else one of the extra rows after outputRows.
std::vector<std::int64_t> OwnRows(const Held& held, int me, std::size_t outputRows)
{
  std::vector<std::int64_t> rows(held.Rows.size() / RowFields, -1);
  std::size_t extra = outputRows;
  for (std::size_t k = 0; k < held.Own; ++k)
  {
    const double* r = &held.Rows[RowFields * k];
    rows[k] = int(r[OriginRank]) == me ? std::int64_t(r[OriginRow]) : std::int64_t(extra++);
  }
  return rows;
}

/// The ghosted core over what this rank holds, into results' rows.
raysuite::KernelSummary Run(Held& held, const std::vector<std::int64_t>& rows, bool velocity,
  const raysuite::KernelSettings& settings, double cellSize, const Box& bounds, const vtkGhostComponentMerge& merge,
  const raysuite::RankReduction& ranks, const raysuite::KernelArrays& results)
{
  const std::size_t n = held.Rows.size() / RowFields;
  std::vector<double> xyz(3 * n), h(n), v(velocity ? 3 * n : 0);
  std::vector<raysuite::BoundaryKind> kinds(n);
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
  raysuite::KernelArrays into = results;
  into.Row = rows.data();
  return raysuite::AnisotropicKernels::Compute(in, settings, into, ranks);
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
  for (const RealField& f : RealFields)
  {
    (results.*f.Array).Put(f.Width, row, r + f.Offset);
  }
  if (results.PreprocessedBy)
  {
    results.PreprocessedBy[row] = std::int32_t(r[ShapedBy]);
  }
}

/// The record of the results in `row` for the output row `to` elsewhere.
void Read(const raysuite::KernelArrays& results, std::size_t row, double to, int me, std::vector<double>& o)
{
  const std::size_t at = o.size();
  o.resize(at + ResultFields);
  double* r = &o[at];
  const bool kernel = results.Role[row] == raysuite::KernelRole::Kernel;
  r[0] = to;
  r[1] = double(results.Role[row]);
  r[2] = double(results.Component[row]);
  for (const RealField& f : RealFields)
  {
    (results.*f.Array).Get(f.Width, row, r + f.Offset);
  }
  r[ShapedBy] = kernel ? double(me) : -1.0;
}

/// Sends the results of the particles other ranks lent this one back to
/// their rank and output row, and writes the ones that come back here; the
/// particles that stayed are marked as shaped here.
void SendBack(vtkMultiProcessController* controller, const Held& held, const std::vector<std::int64_t>& rows,
  const raysuite::KernelArrays& results, std::uint64_t& moved)
{
  const int me = controller->GetLocalProcessId();
  auto out = std::vector<std::vector<double>>(std::size_t(controller->GetNumberOfProcesses()));
  for (std::size_t k = 0; k < held.Own; ++k)
  {
    const std::size_t row = std::size_t(rows[k]);
    if (int(held.Origins[2 * k]) != me)
    {
      Read(results, row, held.Origins[2 * k + 1], me, out[std::size_t(held.Origins[2 * k])]);
    }
    else if (results.PreprocessedBy)
    {
      results.PreprocessedBy[row] = results.Role[row] == raysuite::KernelRole::Kernel ? me : -1;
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
  const Particles& particles, bool velocity, const raysuite::KernelSettings& settings, const Allocate& allocate,
  Traffic& traffic)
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
  std::size_t lent = 0; // particles of other ranks this rank shapes
  for (std::size_t k = 0; k < own.size(); k += RowFields)
  {
    lent += int(own[k + OriginRank]) != ranks.GetRank();
  }
  const raysuite::KernelArrays results = allocate(lent);
  for (traffic.Rounds = 1;; ++traffic.Rounds)
  {
    Held held = WithGhosts(controller, own, partition, width, traffic.BytesMoved);
    const std::size_t ghosts = held.Rows.size() / RowFields - held.Own;
    const vtkGhostComponentMerge merge(controller, held.Lent, held.GhostOffsets);
    const std::vector<std::int64_t> rows = OwnRows(held, ranks.GetRank(), particles.OutputRows);
    raysuite::KernelSummary summary = Run(held, rows, velocity, settings, cellSize, bounds, merge, ranks, results);
    const double needed = raysuite::KernelInput::GhostWidth(settings, hMax, summary.MaxSemiAxis);
    if (needed > width && traffic.Rounds == 1)
    {
      width = needed;
      continue;
    }
    traffic.Own = held.Own;
    traffic.Ghosts = ghosts;
    traffic.GhostWidth = width;
    SendBack(controller, held, rows, results, traffic.BytesMoved);
    return summary;
  }
}
