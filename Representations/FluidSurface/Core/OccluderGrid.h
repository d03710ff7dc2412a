// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "SpatialPartition.h"
#include "SurfaceKernels.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace raysuite::fluid
{

/// A coarse summary of where the whole fluid is, that every rank of a
/// sort-last render holds, for shadow rays that leave the rank's box: a
/// grid of cubes over all ranks' bounds, a cube marked where a particle
/// (kernel or inner sphere centre) lies in it. Each rank marks its own
/// particles, the ranks combine the marks (a maximum), and each rank then
/// drops the cells that lie wholly where its own and ghost kernels answer
/// exactly (its box grown by the ghosts' reach, at least a cell, so that
/// its own particles never shadow it twice). A shadow ray is occluded if
/// the exact kernels or a kept cell stop it. One byte per cell.
class OccluderGrid
{
public:
  using Box = SpatialPartition::Box;
  /// Cubes over bounds, `cells` along its longest axis (at least 1), but
  /// no smaller than minCell: cubes finer than the particle spacing leave
  /// unmarked holes between the particles that shadow rays leak through.
  void Reset(const Box& bounds, int cells, double minCell = 0.0);
  /// The edge Reset() gives the cubes.
  static double CellSize(const Box& bounds, int cells, double minCell = 0.0);
  /// The finest cube to ask for, in units of the average h: finer ones
  /// leave holes between the particles (TestSortLastDomains: at 0.1 h shadow
  /// rays leaked through 133 of 231 shadowed pixels). On the dam break at 4
  /// ranks cubes of h, h/2 and h/4 gave RMSE 2.56, 1.66 and 1.29 against
  /// one rank (no grid: 2.99), at 12, 93 and 727 KiB per rank.
  static constexpr double MinCellOverH = 0.5;
  /// Edge of a cube (0 before Reset()).
  double GetCellSize() const { return this->Cell; }
  /// Marks the cells of the kernel and sphere centres of k inside box.
  void MarkCentres(const SurfaceKernels& k, const Box& box);
  /// One byte per cell (0 or 1), to be combined over the ranks in place.
  std::vector<std::uint8_t>& GetMarks() { return this->Cells; }
  /// Clears the cells that lie wholly inside exact.
  void DropInside(const Box& exact);
  /// Whether origin + t dir meets a marked cell for t in [tMin, tMax]
  /// (the cells along the ray in order, Amanatides and Woo).
  bool Occluded(const double origin[3], const double dir[3], double tMin, double tMax) const;
  std::size_t GetNumberOfCells() const { return this->Cells.size(); }
  std::size_t GetNumberOfMarkedCells() const;

private:
  std::size_t Index(const int c[3]) const
  {
    return (std::size_t(c[2]) * std::size_t(this->Dims[1]) + std::size_t(c[1])) *
      std::size_t(this->Dims[0]) +
      std::size_t(c[0]);
  }
  Box Bounds{ 0.0, -1.0, 0.0, -1.0, 0.0, -1.0 };
  double Cell = 0.0;
  int Dims[3] = { 0, 0, 0 };
  std::vector<std::uint8_t> Cells;
};

} // namespace raysuite::fluid
