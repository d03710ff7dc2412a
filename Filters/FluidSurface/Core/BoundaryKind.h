// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>

namespace raysuite::fluid
{

/// Kind of boundary of a particle (thesis 3.3). Wall and free-surface
/// particles are both treated as boundary by the surface reconstruction.
enum class BoundaryKind : std::uint8_t
{
  Inner = 0,
  Boundary = 1, // free surface
  Isolated = 2,
  Wall = 3,
};

constexpr int BoundaryKindCount = 4;

} // namespace raysuite::fluid
