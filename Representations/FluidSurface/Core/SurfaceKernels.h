// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <vector>

namespace raysuite::fluid
{

/// What the ray caster needs of the preprocessed particles (thesis 3.4.2,
/// end): per kernel its centre (smoothed position), G (row-major), the
/// coefficient det(G)/rho and the AABB half size; per inner sphere its
/// centre and radius; and the average h, which sets the sampling step and
/// the offset of offset culling.
struct SurfaceKernels
{
  std::vector<double> Center;      ///< 3 per kernel
  std::vector<double> G;           ///< 9 per kernel
  std::vector<double> Coefficient; ///< 1 per kernel
  std::vector<double> Extent;      ///< 3 per kernel
  /// Optional attribute for colour mapping, AttributeComponents per kernel
  /// (none: no attribute work at all while tracing).
  std::vector<double> Attribute;
  int AttributeComponents = 0;
  std::vector<double> SphereCenter; ///< 3 per inner sphere
  std::vector<double> SphereRadius; ///< 1 per inner sphere
  double AverageH = 0.0;

  std::size_t GetNumberOfKernels() const { return this->Coefficient.size(); }
  std::size_t GetNumberOfSpheres() const { return this->SphereRadius.size(); }
};

} // namespace raysuite::fluid
