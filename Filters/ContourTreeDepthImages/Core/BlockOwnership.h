// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace raysuite::ctdi
{

/// Cells [Lo, Hi) of a grid per axis (cell i lies between points i and i + 1).
struct CellBox
{
  std::array<std::int64_t, 3> Lo{ 0, 0, 0 }, Hi{ 0, 0, 0 };
  bool Empty() const { return Hi[0] <= Lo[0] || Hi[1] <= Lo[1] || Hi[2] <= Lo[2]; }
  std::int64_t Count() const
  {
    return Empty() ? 0 : (Hi[0] - Lo[0]) * (Hi[1] - Lo[1]) * (Hi[2] - Lo[2]);
  }
};

/// Which rank renders which grid cells when each rank holds a box of grid
/// points (ParaView's pieces: neighbours share their boundary point layer,
/// and overlap further by their ghost levels). Every cell goes to the lowest
/// rank whose points hold all its corners, so no cell is rendered twice.
struct BlockOwnership
{
  /// extents[rank] = { x0, x1, y0, y1, z0, z1 }, inclusive point indices
  /// in the whole grid (x1 < x0: the rank holds nothing). Returns each
  /// rank's cells; error says why when a rank's cells are not one box.
  static std::vector<CellBox> Assign(
    const std::vector<std::array<std::int64_t, 6>>& extents, std::string& error);
};

} // namespace raysuite::ctdi
