// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <vector>

namespace raysuite
{

/// The collective operations the cores need when data is split over ranks.
/// The VTK layer implements it with vtkMultiProcessController; the default
/// one is a single process, so the cores stay usable in situ without MPI.
class RankReduction
{
public:
  virtual ~RankReduction() = default;
  /// Element-wise sum over all ranks, in place.
  virtual void Sum(std::vector<std::uint64_t>& values) const { (void)values; }
  virtual double Max(double value) const { return value; }
  virtual double Min(double value) const { return value; }
};

} // namespace raysuite
