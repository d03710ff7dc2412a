// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "SpatialPartition.h"
#include "SurfaceKernels.h"

#include <cstddef>
#include <vector>

namespace raysuite::fluid
{

/// Moves kernels and inner spheres to the domains they reach: each one goes
/// to every domain its box (the kernel's AABB, the sphere's cube) overlaps,
/// so a domain holds its own kernels plus the ghosts whose support reaches
/// into it, and phi inside the domain is the field of all kernels.
class DomainKernels
{
public:
  /// One flat buffer per domain of what overlaps it, or comes within margin
  /// of it (every attribute component kept), for an all-to-all exchange;
  /// domain skip's stays empty (see KeepOverlapping).
  /// A margin as long as the ambient occlusion rays makes the occlusion of
  /// every hit in the domain exact.
  static std::vector<std::vector<double>> Split(const SurfaceKernels& kernels,
    const SpatialPartition& partition, double margin = 0.0, int skip = -1);

  /// Keeps in place only the kernels and spheres that overlap box or come
  /// within margin of it: a rank's own share, without a second copy.
  static void KeepOverlapping(
    SurfaceKernels& kernels, const SpatialPartition::Box& box, double margin = 0.0);

  /// Appends the kernels and spheres of a buffer made by Split (the same
  /// attribute component count as into's).
  static void Append(const double* buffer, std::size_t size, SurfaceKernels& into);

  /// Kernels of `kernels` whose centre lies outside box: the ghosts.
  static std::size_t CountOutside(const SurfaceKernels& kernels, const SpatialPartition::Box& box);
};

} // namespace raysuite::fluid
