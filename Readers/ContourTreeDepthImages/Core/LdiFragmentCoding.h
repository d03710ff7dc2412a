// SPDX-License-Identifier: BSD-3-Clause
// How format version 2 stores per-fragment depth and normals compactly
// (Documentation/LdiBundleFormat.md, "Fragment coding"): each value as the
// zig-zag mapped residual of a prediction from the same surface in the
// neighbouring pixels, the residuals in layer-major or pixel order. A
// lossless integer transform, shared by the writer (forward) and the reader
// (inverse) so that the two cannot drift apart.
#pragma once

#include <cstdint>
#include <vector>

namespace raysuite::ldi::coding
{

/// The pixel grid a view's fragments lie on: Width*Height counts in pixel
/// order (row-major, row 0 first) and, per fragment in pixel order, its
/// branch id. Only equality of branch ids is used, so ids need not be
/// valid yet (the reader checks them after decoding).
struct FragmentGrid
{
  const std::vector<std::uint32_t>& Counts;
  const std::vector<std::uint32_t>& BranchIds;
  std::uint64_t Width, Height;
};

/// Rows per band: bands of rows are predicted independently (a band's first
/// row looks at no row before it), so that they can be coded in parallel.
constexpr std::uint64_t BandRows = 64;

/// Where an array of residuals keeps each fragment's: in pixel order (that
/// of the view's arrays), or layer-major: the first fragment of every pixel
/// (in pixel order), then every second fragment, and so on.
enum class FragmentOrder
{
  Pixel,
  Layer
};

struct ResidualOrder
{
  FragmentOrder Depth = FragmentOrder::Layer;
  FragmentOrder Normals = FragmentOrder::Layer;
};

/// Depth codes (DepthCode std::uint16_t: quantized16 codes; std::uint32_t:
/// float32 bit patterns) and spheremap normal codes, in pixel order, to
/// their residuals in the given order. Throws std::invalid_argument unless
/// the counts (Width*Height of them) sum to the length of every array.
template <typename DepthCode>
void ToResiduals(const FragmentGrid& grid, const std::vector<DepthCode>& depth,
  const std::vector<std::uint16_t>& normals, ResidualOrder order,
  std::vector<DepthCode>& depthResiduals, std::vector<std::uint16_t>& normalResiduals);

/// The inverse: residuals back to the codes, in pixel order. Any residuals
/// decode to some codes; nothing is read outside the arrays (same checks).
/// Neither function works in place: outputs and inputs are other vectors.
template <typename DepthCode>
void FromResiduals(const FragmentGrid& grid, const std::vector<DepthCode>& depthResiduals,
  const std::vector<std::uint16_t>& normalResiduals, ResidualOrder order,
  std::vector<DepthCode>& depth, std::vector<std::uint16_t>& normals);

/// Zig-zag mapping of a difference modulo 2^bits (T unsigned) read as a
/// signed number: 0, -1, 1, -2, ... become 0, 1, 2, 3, ...
template <typename T>
constexpr T ZigZag(T difference)
{
  constexpr T top = T(T(1) << (8 * sizeof(T) - 1));
  const T twice = T(difference << 1);
  return (difference & top) ? T(~twice) : twice;
}
template <typename T>
constexpr T UnZigZag(T code)
{
  const T half = T(code >> 1);
  return (code & 1) ? T(~half) : half;
}

} // namespace raysuite::ldi::coding
