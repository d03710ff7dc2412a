// SPDX-License-Identifier: BSD-3-Clause
#include "OccluderGrid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace raysuite::fluid
{

double OccluderGrid::CellSize(const Box& bounds, int cells, double minCell)
{
  const double longest =
    std::max({ bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4], 0.0 });
  const double cell = std::max(longest / std::max(cells, 1), minCell);
  return cell > 0.0 ? cell : 1.0;
}

void OccluderGrid::Reset(const Box& bounds, int cells, double minCell)
{
  this->Bounds = bounds;
  cells = std::max(cells, 1);
  this->Cell = CellSize(bounds, cells, minCell);
  for (int a = 0; a < 3; ++a)
  {
    const double extent = std::max(bounds[2 * a + 1] - bounds[2 * a], 0.0);
    this->Dims[a] = std::clamp(int(std::ceil(extent / this->Cell)), 1, cells);
  }
  this->Cells.assign(
    std::size_t(this->Dims[0]) * std::size_t(this->Dims[1]) * std::size_t(this->Dims[2]), 0);
}

void OccluderGrid::MarkCentres(const SurfaceKernels& k, const Box& box)
{
  auto mark = [this, &box](const double* p)
  {
    int c[3];
    for (int a = 0; a < 3; ++a)
    {
      if (!(p[a] >= box[2 * a] && p[a] <= box[2 * a + 1]))
      {
        return; // another rank's particle (a ghost here)
      }
      c[a] = std::clamp(
        int(std::floor((p[a] - this->Bounds[2 * a]) / this->Cell)), 0, this->Dims[a] - 1);
    }
    this->Cells[this->Index(c)] = 1;
  };
  for (std::size_t i = 0; i < k.GetNumberOfKernels(); ++i)
  {
    mark(&k.Center[3 * i]);
  }
  for (std::size_t i = 0; i < k.GetNumberOfSpheres(); ++i)
  {
    mark(&k.SphereCenter[3 * i]);
  }
}

void OccluderGrid::DropInside(const Box& exact)
{
  int lo[3], hi[3]; // cells whose cube lies wholly inside exact
  for (int a = 0; a < 3; ++a)
  {
    lo[a] = std::max(0, int(std::ceil((exact[2 * a] - this->Bounds[2 * a]) / this->Cell)));
    hi[a] = std::min(
      this->Dims[a], int(std::floor((exact[2 * a + 1] - this->Bounds[2 * a]) / this->Cell)));
  }
  int c[3];
  for (c[2] = lo[2]; c[2] < hi[2]; ++c[2])
  {
    for (c[1] = lo[1]; c[1] < hi[1]; ++c[1])
    {
      for (c[0] = lo[0]; c[0] < hi[0]; ++c[0])
      {
        this->Cells[this->Index(c)] = 0;
      }
    }
  }
}

bool OccluderGrid::Occluded(
  const double origin[3], const double dir[3], double tMin, double tMax) const
{
  if (this->Cells.empty() || !SpatialPartition::Clip(this->Bounds, origin, dir, tMin, tMax))
  {
    return false;
  }
  // The cell at tMin, and per axis the t of the next cell boundary and the
  // t between boundaries.
  int c[3], step[3];
  double next[3], delta[3];
  const double inf = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a)
  {
    const double x = origin[a] + tMin * dir[a] - this->Bounds[2 * a];
    c[a] = std::clamp(int(std::floor(x / this->Cell)), 0, this->Dims[a] - 1);
    step[a] = dir[a] > 0.0 ? 1 : -1;
    if (dir[a] == 0.0)
    {
      next[a] = delta[a] = inf;
      continue;
    }
    const double boundary = (c[a] + (dir[a] > 0.0 ? 1 : 0)) * this->Cell;
    next[a] = tMin + (boundary - x) / dir[a];
    delta[a] = this->Cell / std::abs(dir[a]);
  }
  for (double t = tMin; t <= tMax;)
  {
    if (this->Cells[this->Index(c)])
    {
      return true;
    }
    const int a = next[0] < next[1] ? (next[0] < next[2] ? 0 : 2) : (next[1] < next[2] ? 1 : 2);
    t = next[a];
    next[a] += delta[a];
    c[a] += step[a];
    if (c[a] < 0 || c[a] >= this->Dims[a])
    {
      return false;
    }
  }
  return false;
}

std::size_t OccluderGrid::GetNumberOfMarkedCells() const
{
  return std::size_t(std::count(this->Cells.begin(), this->Cells.end(), std::uint8_t(1)));
}

} // namespace raysuite::fluid
