// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "FrontOpacity.h"
#include "MacroCells.h"
#include "PixelCamera.h"
#include "TileImage.h"
#include "TransferFunction.h"
#include "VolumeBlocks.h"

#include <array>
#include <vector>

namespace raysuite::tv
{

struct RayCastOptions
{
  /// World units; 0: the volume's smallest spacing (SampleDistanceOf).
  double SampleDistance = 0.0;
  /// Stop a ray at this opacity (1: never). 1 - 1/255: what is behind
  /// changes no 8-bit level. Over tiles, the opacity a tile is saturated at
  /// (the blocks behind it are cancelled): a ray in a block behind ends
  /// where a single ray would.
  float EarlyTermination = 0.996f;
  float SignificantOpacity = 0.01f; ///< depth is written at the first sample this opaque by itself
  /// Gradient (Phong) shading under a headlight; the gradient is computed
  /// only when this is on.
  bool Shading = false;
  float Ambient = 0.3f, Diffuse = 0.7f, Specular = 0.2f, SpecularPower = 20.f;
  /// Unshaded rays in packets of 8 neighbouring pixels with AVX2 where the
  /// CPU has it (false: one ray at a time, the reference the packets are
  /// tested against).
  bool Packets = true;
  /// Space leaping inside blocks: the volume's macro cells (built from the
  /// same volume; null: none). Each caster tests them against its transfer
  /// function once and marches each ray only through the runs of its
  /// samples outside transparent macro cells: the same picture, bit for
  /// bit, with fewer samples.
  const MacroCells* Leap = nullptr;
};

/// The distance between samples: requested, or when 0 the smallest spacing.
/// Throws std::invalid_argument when negative or not finite.
double SampleDistanceOf(double requested, const std::array<double, 3>& spacing);

/// Ray casts one block into one tile: along each pixel's ray, the samples
/// of the global lattice t = k * SampleDistance that fall in the block's
/// half-open ray interval [t_in, t_out) (so every sample belongs to exactly
/// one block), trilinear from the volume, classified by the transfer
/// function, accumulated front to back.
class BlockRayCaster
{
public:
  /// wholeCells: cells of the whole volume per axis, when the volume is one
  /// piece of it (the last block along an axis owns the far face).
  /// table: tf.ForStep(options.SampleDistance) when the caller has it
  /// already (one per frame for many casters).
  BlockRayCaster(const ScalarVolume& volume, const TransferFunction& tf,
    const RayCastOptions& options, const std::array<std::int64_t, 3>* wholeCells = nullptr,
    const std::vector<std::array<float, 4>>* table = nullptr);

  /// Adds to counters.Samples / NanSamples. pixels: the image pixels
  /// [x0, x1) x [y0, y1) the block can cover (its screen rectangle), to skip
  /// the others of the tile; null: all of them. blank: the tile holds
  /// nothing yet, not even zeros (TileImage::Allocate): every pixel of it is
  /// written, transparent and without depth where the ray takes no sample
  /// (pixels must then be null). front: the opacity already in front of
  /// the block, so rays stop where the whole ray is opaque enough and take
  /// no sample where it is already (null: nothing in front).
  void Render(const PixelCamera& camera, const PixelCamera::Frame& frame,
    const VolumeBlocks::Block& block, TileImage& tile, VolumeCounters& counters,
    const std::array<int, 4>* pixels = nullptr, bool blank = false,
    const FrontOpacity* front = nullptr) const;

private:
  class TileCaster; // one Render's rays (BlockRayCaster.cpp)
  const ScalarVolume& Volume;
  const TransferFunction& Tf;
  RayCastOptions Options;
  std::vector<std::array<float, 4>> Table; ///< premultiplied, for the sample distance
  double InverseSpacing[3];
  bool Flat[3]; ///< an axis of one vertex: no interpolation along it
  std::int64_t Stride[3], Step[3], Cells[3], WholeCells[3];
  const MacroCells* Macro = nullptr;          ///< Options.Leap when some macro cell is transparent
  std::vector<std::uint8_t> MacroTransparent; ///< per macro cell, against Tf
};

} // namespace raysuite::tv
