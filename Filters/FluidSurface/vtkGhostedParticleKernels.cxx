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
  raysuite::fluid::RealOutput raysuite::fluid::KernelArrays::*Array;
};
constexpr RealField RealFields[] = { { 3, 3, &raysuite::fluid::KernelArrays::Smoothed },
  { 6, 9, &raysuite::fluid::KernelArrays::G }, { 15, 3, &raysuite::fluid::KernelArrays::Stretch },
  { 18, 4, &raysuite::fluid::KernelArrays::Rotation },
  { 22, 3, &raysuite::fluid::KernelArrays::Extent },
  { 25, 1, &raysuite::fluid::KernelArrays::Density },
  { 26, 1, &raysuite::fluid::KernelArrays::Coefficient },
  { 27, 1, &raysuite::fluid::KernelArrays::InnerRadius } };
constexpr std::size_t ShapedBy = 28;
constexpr std::size_t ResultFields = 29;

using Box = raysuite::fluid::SpatialPartition::Box;

/// What this rank works on, as the core reads it: its own particles (those
/// in its box), then the ghosts lent to it; and where the own ones came
/// from.
struct Held
{
  std::size_t Own = 0;
  bool Velocity = false;         ///< whether any rank has velocities
  std::vector<double> XYZ, H, V; ///< V: 3 per particle, empty without velocity
  std::vector<raysuite::fluid::BoundaryKind> Kinds;
  std::vector<double> Origins;                ///< origin rank and row of each own particle
  std::vector<std::vector<std::size_t>> Lent; ///< own particles sent to each rank as ghosts
  std::vector<std::size_t> GhostOffsets;      ///< per source rank, into the particles

  std::size_t Size() const { return this->H.size(); }

  /// Appends count particles of `width` fields each (x y z h kind vx vy vz ...).
  void Append(const double* rows, std::size_t count, std::size_t width)
  {
    for (std::size_t k = 0; k < count; ++k)
    {
      const double* r = rows + width * k;
      this->XYZ.insert(this->XYZ.end(), r, r + 3);
      this->H.push_back(r[3]);
      this->Kinds.push_back(raysuite::fluid::BoundaryKind(int(r[Kind])));
      if (this->Velocity)
      {
        this->V.insert(this->V.end(), r + RowField::Velocity, r + RowField::Velocity + 3);
      }
    }
  }

  /// Particle k's row for another rank: x y z h kind vx vy vz.
  void Row(std::size_t k, double* r) const
  {
    std::copy_n(&this->XYZ[3 * k], 3, r);
    r[3] = this->H[k];
    r[Kind] = double(this->Kinds[k]);
    for (std::size_t a = 0; a < 3; ++a)
    {
      r[RowField::Velocity + a] = this->V.empty() ? 0.0 : this->V[3 * k + a];
    }
  }

  void DropGhosts()
  {
    this->XYZ.resize(3 * this->Own);
    this->H.resize(this->Own);
    this->Kinds.resize(this->Own);
    this->V.resize(this->Velocity ? 3 * this->Own : 0);
  }
};

/// What a ghost carries: x y z h kind vx vy vz.
constexpr std::size_t GhostFields = 8;

/// Lower and upper corners of all ranks' particles.
Box GlobalBounds(const raysuite::fluid::RankReduction& ranks, const std::vector<double>& xyz)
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
Held Redistributed(vtkMultiProcessController* controller,
  const vtkGhostedParticleKernels::Particles& p, bool velocity,
  const raysuite::fluid::SpatialPartition& partition, std::uint64_t& moved)
{
  const int me = controller->GetLocalProcessId();
  auto out = std::vector<std::vector<double>>(std::size_t(partition.GetNumberOfDomains()));
  for (std::size_t k = 0; k < p.Count; ++k)
  {
    const std::size_t i = std::size_t(p.Valid[k]);
    const double x[3] = { p.XYZ[3 * i], p.XYZ[3 * i + 1], p.XYZ[3 * i + 2] };
    int to = -1;
    partition.ForEachOverlapping(
      x, x, [&to](int d) { to = to < 0 ? d : to; }); // a face: the first box
    std::vector<double>& o = out[std::size_t(std::max(to, 0))];
    o.insert(o.end(), x, x + 3);
    o.push_back(p.H[i]);
    o.push_back(double(p.Kinds[i]));
    for (std::size_t a = 0; a < 3; ++a)
    {
      o.push_back(p.Velocity ? p.Velocity[3 * i + a] : 0.0);
    }
    o.push_back(double(me));
    o.push_back(double(i));
  }
  std::vector<int> offsets;
  const std::vector<double> others =
    vtkControllerAllToAll::Exchange(controller, out, offsets, moved);
  Held held;
  held.Velocity = velocity;
  const std::vector<double>* parts[] = { &out[std::size_t(me)], &others };
  for (const std::vector<double>* rows : parts)
  {
    held.Append(rows->data(), rows->size() / RowFields, RowFields);
    for (std::size_t k = 0; k < rows->size(); k += RowFields)
    {
      held.Origins.push_back((*rows)[k + OriginRank]);
      held.Origins.push_back((*rows)[k + OriginRow]);
    }
    if (rows == &out[std::size_t(me)])
    {
      std::vector<double>().swap(out[std::size_t(me)]);
    }
  }
  held.Own = held.Size();
  return held;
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

/// Replaces held's ghosts by the other ranks' particles within width of
/// this rank's box.
void WithGhosts(vtkMultiProcessController* controller, Held& held,
  const raysuite::fluid::SpatialPartition& partition, double width, std::uint64_t& moved)
{
  const int ranks = partition.GetNumberOfDomains(), me = controller->GetLocalProcessId();
  held.DropGhosts();
  held.Lent.assign(std::size_t(ranks), {});
  held.GhostOffsets.clear();
  auto out = std::vector<std::vector<double>>(std::size_t(ranks));
  double r[GhostFields];
  for (std::size_t k = 0; k < held.Own; ++k)
  {
    for (int d = 0; d < ranks; ++d)
    {
      if (d != me && DistanceToBox(&held.XYZ[3 * k], partition.GetBox(d)) <= width)
      {
        held.Row(k, r);
        out[std::size_t(d)].insert(out[std::size_t(d)].end(), r, r + GhostFields);
        held.Lent[std::size_t(d)].push_back(k);
      }
    }
  }
  std::vector<int> offsets;
  const std::vector<double> ghosts =
    vtkControllerAllToAll::Exchange(controller, out, offsets, moved);
  held.Append(ghosts.data(), ghosts.size() / GhostFields, GhostFields);
  for (const int o : offsets)
  {
    held.GhostOffsets.push_back(held.Own + std::size_t(o) / GhostFields);
  }
}

/// Where the core writes each own particle's results: its output row when
/// it came from this rank, else one of the extra rows after outputRows.
std::vector<std::int64_t> OwnRows(const Held& held, int me, std::size_t outputRows)
{
  std::vector<std::int64_t> rows(held.Size(), -1);
  std::size_t extra = outputRows;
  for (std::size_t k = 0; k < held.Own; ++k)
  {
    const bool mine = int(held.Origins[2 * k]) == me;
    rows[k] = mine ? std::int64_t(held.Origins[2 * k + 1]) : std::int64_t(extra++);
  }
  return rows;
}

/// The ghosted core over what this rank holds, into results' rows.
raysuite::fluid::KernelSummary Run(const Held& held, const std::vector<std::int64_t>& rows,
  bool velocity, const raysuite::fluid::KernelSettings& settings, double cellSize,
  const Box& bounds, const vtkGhostComponentMerge& merge,
  const raysuite::fluid::RankReduction& ranks, const raysuite::fluid::KernelArrays& results)
{
  const double origin[3] = { bounds[0], bounds[2], bounds[4] };
  raysuite::fluid::KernelInput in;
  in.Count = held.Size();
  in.XYZ = held.XYZ.data();
  in.H = held.H.data();
  in.Kinds = held.Kinds.data();
  in.Velocity = velocity ? raysuite::fluid::RealInput(held.V.data()) : raysuite::fluid::RealInput();
  in.Owned = held.Own;
  in.CellSize = cellSize;
  in.GridOrigin = origin;
  in.Merge = &merge;
  raysuite::fluid::KernelArrays into = results;
  into.Row = rows.data();
  return raysuite::fluid::AnisotropicKernels::Compute(in, settings, into, ranks);
}

/// One result record (see ResultFields) into results' row.
void Write(const double* r, const raysuite::fluid::KernelArrays& results)
{
  const std::size_t row = std::size_t(r[0]);
  if (results.Role)
  {
    results.Role[row] = raysuite::fluid::KernelRole(int(r[1]));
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
void Read(const raysuite::fluid::KernelArrays& results, std::size_t row, double to, int me,
  std::vector<double>& o)
{
  const std::size_t at = o.size();
  o.resize(at + ResultFields);
  double* r = &o[at];
  const bool kernel = results.Role[row] == raysuite::fluid::KernelRole::Kernel;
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
void SendBack(vtkMultiProcessController* controller, const Held& held,
  const std::vector<std::int64_t>& rows, const raysuite::fluid::KernelArrays& results,
  std::uint64_t& moved)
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
      results.PreprocessedBy[row] =
        results.Role[row] == raysuite::fluid::KernelRole::Kernel ? me : -1;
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

raysuite::fluid::KernelSummary vtkGhostedParticleKernels::Compute(
  vtkMultiProcessController* controller, const Particles& particles, bool velocity,
  const raysuite::fluid::KernelSettings& settings, const Allocate& allocate, Traffic& traffic)
{
  const vtkControllerRankReduction ranks(controller);
  std::vector<double> positions(3 * particles.Count);
  // The common grid: all ranks' average h, from the corner of all particles.
  double hSum = 0.0, hMax = 0.0;
  for (std::size_t k = 0; k < particles.Count; ++k)
  {
    const std::size_t i = std::size_t(particles.Valid[k]);
    for (std::size_t a = 0; a < 3; ++a)
    {
      positions[3 * k + a] = particles.XYZ[3 * i + a];
    }
    hSum += particles.H[i];
    hMax = std::max(hMax, particles.H[i]);
  }
  const Box bounds = GlobalBounds(ranks, positions);
  std::vector<std::uint64_t> count{ particles.Count };
  ranks.Sum(count);
  double hTotal = 0.0;
  controller->AllReduce(&hSum, &hTotal, 1, vtkCommunicator::SUM_OP);
  const double cellSize = count[0] ? hTotal / double(count[0]) : 1.0;
  hMax = ranks.Max(hMax);
  const raysuite::fluid::SpatialPartition partition = raysuite::fluid::SpatialPartition::Build(
    positions.data(), particles.Count, bounds, ranks.GetNumberOfRanks(), ranks);
  std::vector<double>().swap(positions);
  Held held = Redistributed(controller, particles, velocity, partition, traffic.BytesMoved);

  // First with kernels reaching 2 h_max (the dam break's reach 1.8 h), again
  // wider if they reach further (collective: MaxSemiAxis is every rank's).
  double width = raysuite::fluid::KernelInput::GhostWidth(settings, hMax, 2.0 * hMax);
  std::size_t lent = 0; // particles of other ranks this rank shapes
  for (std::size_t k = 0; k < held.Own; ++k)
  {
    lent += int(held.Origins[2 * k]) != ranks.GetRank();
  }
  const raysuite::fluid::KernelArrays results = allocate(lent);
  for (traffic.Rounds = 1;; ++traffic.Rounds)
  {
    WithGhosts(controller, held, partition, width, traffic.BytesMoved);
    const vtkGhostComponentMerge merge(controller, held.Lent, held.GhostOffsets);
    const std::vector<std::int64_t> rows = OwnRows(held, ranks.GetRank(), particles.OutputRows);
    raysuite::fluid::KernelSummary summary =
      Run(held, rows, velocity, settings, cellSize, bounds, merge, ranks, results);
    const double needed =
      raysuite::fluid::KernelInput::GhostWidth(settings, hMax, summary.MaxSemiAxis);
    if (needed > width && traffic.Rounds == 1)
    {
      width = needed;
      continue;
    }
    traffic.Own = held.Own;
    traffic.Ghosts = held.Size() - held.Own;
    traffic.GhostWidth = width;
    SendBack(controller, held, rows, results, traffic.BytesMoved);
    return summary;
  }
}
