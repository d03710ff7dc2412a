// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <vector>

namespace raysuite::tv
{

/// A front-to-back order of disjoint axis-aligned boxes seen from a point:
/// recursively an axis-aligned plane that separates the boxes into two
/// groups is found and the group on the eye's side goes first (a BSP
/// traversal). Any ray from the eye then meets the boxes in that order.
/// The ranks' pieces of a ParaView image (k-d splits of the extent) always
/// have such planes; boxes that have none are an error.
struct AxisBox
{
  std::array<double, 3> Low, High;
};

/// Indices into boxes, nearest first. eye: the camera position (for a
/// parallel projection a point far behind the image plane).
std::vector<int> BoxVisibilityOrder(
  const std::vector<AxisBox>& boxes, const std::array<double, 3>& eye);

} // namespace raysuite::tv
