// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "FragmentMerge.h"

#include <cstdint>
#include <vector>

namespace raysuite::ctdi
{

/// A block's fragments of one view as bytes to send to the rank that
/// merges: only pixels that hold fragments (index, count and entry flag)
/// and the fragments (depth, branch, normal code, optional scalar), so the
/// message is O(fragments), never O(pixels) or O(field).
struct FragmentPacking
{
  static std::vector<char> Pack(const BlockFragments& block);
  /// camera: the view's (its Width x Height pixels; Near/Far as rendered).
  static BlockFragments Unpack(const char* data, std::size_t size, const ldi::Camera& camera);
};

} // namespace raysuite::ctdi
