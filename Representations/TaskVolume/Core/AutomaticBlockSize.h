// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "RankGroup.h"
#include "TransferFunction.h"
#include "VolumeBlocks.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace raysuite::tv
{

/// The block size of a frame left to the renderer, as an index into cuts:
/// cuts of one volume into blocks, smallest first. Empty space is skipped
/// per block, so a sparse volume wants small blocks; a dense one renders
/// faster in large blocks, with fewer render tasks and fewer ray set-ups (a
/// ray is set up once per block it crosses). The 256^3 wavelet at 1080p
/// takes 0.15-0.17 s in blocks of 32, 0.12-0.13 s in 64, 0.10-0.11 s in
/// 128. The largest cut wins whose non-empty blocks under tf hold at most a
/// quarter more cells than the smallest cut's (the sparse jet's blocks of
/// 64 hold 1.5 times as many, and render 16% slower than blocks of 32).
/// Collective over ranks (every rank gets the same answer); ranks may be null.
/// The block sizes an automatic block size chooses from, smallest first.
inline constexpr std::int64_t AutomaticBlockSizes[] = { 32, 64, 128 };

std::size_t AutomaticBlockSize(
  const std::vector<const VolumeBlocks*>& cuts, const TransferFunction& tf, const RankGroup* ranks);

} // namespace raysuite::tv
