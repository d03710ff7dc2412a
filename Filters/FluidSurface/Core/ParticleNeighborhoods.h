// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "BoundaryKind.h"
#include "HashGrid.h"
#include "RankReduction.h"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace raysuite::fluid
{

/// Parameters of the neighbourhood analysis; defaults are the thesis values.
struct NeighborhoodSettings
{
  /// Ideal particle spacing as a fraction of h (thesis 3.3: about 0.4 h).
  double SpacingFactor = 0.4;
  /// Fewer neighbours within h than this makes a particle isolated (thesis
  /// 3.4.2 treats particles with less than 20 neighbours as isolated).
  std::uint32_t IsolatedNeighborThreshold = 20;
  /// A non-isolated particle with fewer neighbours than this fraction of the
  /// full-neighbourhood count (upper quartile over non-isolated particles) lies on a
  /// boundary: a particle on a flat surface sees half a sphere, one spacing
  /// inside about 65%.
  double BoundaryNeighborRatio = 0.7;
};

/// The neighbourhood analysis behind the Particle Neighborhoods filter: the
/// smoothing length estimate, neighbour counts and boundary classification.
///
/// Data split over ranks is given as the rank's own particles followed by
/// ghost copies of other ranks' particles near its bounds; every result is
/// for the owned particles only and, with enough ghosts, identical to the
/// single-rank result. All loops run on TBB.
class ParticleNeighborhoods
{
public:
  static constexpr std::size_t NoInvalid = std::numeric_limits<std::size_t>::max();

  /// Index of the first point with a NaN or infinite coordinate, or NoInvalid.
  static std::size_t FindNonFiniteCoordinate(const double* xyz, std::size_t count);

  /// Index of the first smoothing length that is not finite and positive.
  static std::size_t FindInvalidSmoothingLength(const double* h, std::size_t count);

  /// A cell size that keeps a first grid cheap for any point cloud, from the
  /// bounding box (at least one point per cell on average).
  static double CoarseCellSize(const double* xyz, std::size_t count);

  /// Median nearest-neighbour distance over every `stride`-th owned point
  /// (a cheap spacing estimate used to size grids and ghost layers).
  static double SampledSpacing(const HashGrid<double>& grid, std::size_t owned, std::size_t stride);

  /// Nearest-neighbour distance of each owned point. Distances above
  /// `trustedDistance` become +infinity: beyond the ghost layer they are only
  /// upper bounds and must not depend on how data is split.
  static std::vector<double> NearestNeighborDistances(
    const HashGrid<double>& grid, std::size_t owned, double trustedDistance);

  /// First guess h0 = median nearest-neighbour distance / SpacingFactor over
  /// all ranks. Returns +infinity when the median is not trusted (ghost layer
  /// too thin) and NaN when no rank has two points.
  static double EstimateSmoothingLength(const HashGrid<double>& grid, std::size_t owned,
    double trustedDistance, const NeighborhoodSettings& settings, const RankReduction& ranks);

  /// Refines the first guess: the nearest-neighbour distance of irregular
  /// clouds is shorter than their spacing (cube root of the volume per
  /// particle), so full neighbourhoods within h0 hold `referenceCount` + 1
  /// particles instead of 4/3 pi / SpacingFactor^3. Returns h such that the
  /// spacing measured in full neighbourhoods is SpacingFactor * h; h0 itself
  /// when no particle has a full neighbourhood (all isolated).
  static double SmoothingLengthFromDensity(
    double h0, double referenceCount, const NeighborhoodSettings& settings);

  /// Number of other points within h[i] of each owned point i.
  static std::vector<std::uint32_t> CountNeighbors(
    const HashGrid<double>& grid, std::size_t owned, const double* h);

  /// Full-neighbourhood count: upper quartile of the counts of non-isolated
  /// particles over all ranks (0 when every particle is isolated).
  static double ReferenceNeighborCount(const std::vector<std::uint32_t>& counts,
    const NeighborhoodSettings& settings, const RankReduction& ranks);

  /// Inner / boundary / isolated from neighbour counts.
  static std::vector<BoundaryKind> Classify(const std::vector<std::uint32_t>& counts,
    double referenceCount, const NeighborhoodSettings& settings);
};

} // namespace raysuite::fluid
