// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "LdiBundle.h"

#include <cstdint>
#include <vector>

namespace raysuite::ctdi
{

/// One block's fragments of a view (LayeredDepthRenderer::RenderBlock):
/// Entry[pixel] = 1 where the pixel's first fragment is the ray's entry
/// into the block. Counts may be empty for a block that holds nothing.
struct BlockFragments
{
  ldi::View View;
  std::vector<std::uint8_t> Entry;
};

/// Merges the blocks' fragments of one view into the whole volume's (the
/// same as LayeredDepthRenderer::Render of the whole grid): per pixel the
/// blocks' runs in depth order (a ray crosses each box once), an entry
/// fragment dropped where the ray already was in its branch (the last kept
/// fragment's, or the root branch 0 before any when RootEntryFragments is
/// off), then truncated to MaximumLayers.
struct FragmentMerge
{
  /// camera: the view's (Near and Far as every block rendered them).
  /// keepEntries keeps every entry fragment (a test's negative control).
  static ldi::View Merge(const ldi::Camera& camera,
    const std::vector<const BlockFragments*>& blocks, std::uint32_t maximumLayers,
    bool rootEntryFragments, bool keepEntries = false);
};

} // namespace raysuite::ctdi
