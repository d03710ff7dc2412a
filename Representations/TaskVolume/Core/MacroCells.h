// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "TransferFunction.h"
#include "VolumeBlocks.h"

#include <array>
#include <cstdint>
#include <vector>

namespace raysuite::tv
{

/// Space leaping inside blocks: the volume's cells grouped into macro cells
/// of Size^3 cells on the piece's grid (macro cell m covers the piece's
/// cells [m Size, (m + 1) Size)), each with the range of the values a
/// sample in it can take. Built once per volume; per frame Transparent()
/// tells, against the transfer function, which macro cells a ray may skip
/// (BlockRayCaster then marches only the runs of its samples in the
/// others).
///
/// A sample in a cell is a convex combination of the cell's 8 vertices, so
/// its value lies in the range of the vertices of its macro cell's cells.
/// The range is taken over one more vertex layer on every side, so that a
/// sample a ray setup in double precision puts in this macro cell while the
/// march (in float, relative to the block) puts it in the neighbouring cell
/// is still covered; and a macro cell is transparent only when the table
/// entries of its range and one entry on either side have zero opacity
/// (the march rounds in float where the test rounds in double). A skipped
/// sample would have added exactly nothing (zero opacity, premultiplied
/// colour zero), so the picture is the one without leaping, bit for bit.
struct MacroCells
{
  std::int64_t Size = 8;                        ///< cells per macro cell edge
  std::array<std::int64_t, 3> Dims{ 0, 0, 0 };  ///< of the volume they were built from
  std::array<std::int64_t, 3> Count{ 0, 0, 0 }; ///< macro cells per axis
  std::vector<float> Min,
    Max; ///< per macro cell (x fastest): non-NaN values in reach; Min > Max: none

  MacroCells() = default;
  MacroCells(const ScalarVolume& volume, std::int64_t size = 8);

  /// Per macro cell 1 where no sample can be visible under tf, else 0.
  std::vector<std::uint8_t> Transparent(const TransferFunction& tf) const;

  /// The part of a block that can be visible: the cells [low, high) of
  /// the block's cells [cell0, cell1) (the piece's cell indices) that lie in
  /// macro cells not transparent (transparent: from Transparent()), as one
  /// box; false when every macro cell the block reaches is transparent.
  bool VisibleCells(const std::vector<std::uint8_t>& transparent,
    const std::array<std::int64_t, 3>& cell0, const std::array<std::int64_t, 3>& cell1,
    std::array<std::int64_t, 3>& low, std::array<std::int64_t, 3>& high) const;

  std::size_t Index(std::int64_t i, std::int64_t j, std::int64_t k) const
  {
    return std::size_t(i + Count[0] * (j + Count[1] * k));
  }
};

} // namespace raysuite::tv
