// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "RankGroup.h"
#include "TransferFunction.h"
#include "VolumeBlocks.h"

#include <cstdint>

namespace raysuite::tv
{

/// The block size of a frame left to the renderer: small or large, two cuts
/// of one volume (blocks of an edge and of twice that edge). Empty space is
/// skipped per block, so a sparse volume wants small blocks; a dense one
/// renders faster in large blocks: fewer render tasks, and a ray is set up
/// once per block it crosses (the 256^3 wavelet at 1080p: 0.124 s in blocks
/// of 64 against 0.163 s in blocks of 32). The large ones win unless their
/// non-empty blocks under tf hold over a quarter more cells than the small
/// ones' (the jet: 1.5 times as many, and 16% slower). Collective over
/// ranks (every rank gets the same answer), ranks may be null.
std::int64_t AutomaticBlockSize(
  const VolumeBlocks& small, const VolumeBlocks& large, const TransferFunction& tf, const RankGroup* ranks);

} // namespace raysuite::tv
