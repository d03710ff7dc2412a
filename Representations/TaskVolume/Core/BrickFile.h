// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "VolumeBlocks.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace raysuite::tv
{

/// A volume stored as bricks for on-demand reading (offline rendering,
/// thesis 5.5.2): an HDF5 file whose dataset "bricks" holds one brick per
/// chunk, each brick B^3 cells with its far vertex layer (the ghost layer
/// trilinear sampling needs), so a block is one chunk read. Per brick the
/// range of its non-NaN values and its NaN count are stored too, so empty
/// bricks are skipped without reading them. Layout:
/// Documentation/TaskVolume.md.
struct BrickFileInfo
{
  std::array<std::int64_t, 3> Dims{}; ///< vertices of the whole volume
  std::array<double, 3> Origin{}, Spacing{};
  std::int64_t Brick = 0;              ///< cells per brick edge
  std::array<std::int64_t, 3> Count{}; ///< bricks per axis
  std::array<std::int64_t, 3>
    BrickDims{}; ///< stored vertices per brick (B + 1, or 1 on a flat axis)
  std::string ArrayName;
  /// Per brick, x fastest: the range of its non-NaN values (infinities
  /// included: they clamp to the transfer function's ends, as in memory).
  std::vector<float> Min, Max;
  std::vector<std::uint64_t> Nans;
  /// Finite range of the whole volume ([0, 0] when no value is finite):
  /// an infinity never reaches a transfer function's range.
  float ValueMin = 0, ValueMax = 0;
  /// NaN and infinite vertices of the whole volume; -1 in files written
  /// before it was stored.
  std::int64_t NonFinite = -1;
  /// The file's stored range was not finite (written before the finite range
  /// was stored): ValueMin/ValueMax are the finite extrema of its bricks
  /// instead, which may be narrower than the finite range.
  bool RangeFromBricks = false;
  /// The volume at the bricks' corners (global vertex min(i B, dims - 1)),
  /// PreviewDims() of them, x fastest: a coarse picture without reading a
  /// brick.
  std::vector<float> Preview;

  std::array<std::int64_t, 3> PreviewDims() const
  {
    return { Dims[0] == 1 ? 1 : Count[0] + 1, Dims[1] == 1 ? 1 : Count[1] + 1,
      Dims[2] == 1 ? 1 : Count[2] + 1 };
  }

  std::size_t Bricks() const { return std::size_t(Count[0] * Count[1] * Count[2]); }
  std::size_t BrickValues() const
  {
    return std::size_t(BrickDims[0] * BrickDims[1] * BrickDims[2]);
  }
};

/// Writes volume (the whole of it) as a brick file. progress(fraction) is
/// called now and then. Throws std::runtime_error; on failure no file is
/// left behind.
void WriteBrickFile(const std::string& path, const ScalarVolume& volume, std::int64_t brick,
  const std::string& arrayName, bool compress = false,
  const std::function<void(double)>& progress = {});

/// Reads a brick file's description at once and its bricks on request, from
/// any thread (HDF5 is called under the process's raysuite::hdf5::Hdf5Lock:
/// Debian's build is not thread-safe). Throws std::runtime_error naming the file on anything
/// malformed.
class BrickFileReader
{
public:
  explicit BrickFileReader(const std::string& path);
  ~BrickFileReader();

  const BrickFileInfo& Info() const { return Description; }
  const std::string& Path() const { return FilePath; }
  /// Brick b's BrickValues() vertices (x fastest) into values.
  void ReadBrick(std::size_t b, float* values) const;

private:
  struct Handles;
  std::string FilePath;
  BrickFileInfo Description;
  std::unique_ptr<Handles> Hdf5;
};

/// The bricks of a brick file this rank renders, loaded on first use and
/// kept: their blocks (one per brick, metadata from the file), and each
/// brick's data as its own ScalarVolume once loaded.
class BrickCache
{
public:
  /// bricks: the file's brick indices this rank holds.
  BrickCache(std::shared_ptr<const BrickFileReader> file, const std::vector<std::size_t>& bricks);

  const VolumeBlocks& Blocks() const { return Metadata; }
  /// The grid of the whole volume (no values).
  const ScalarVolume& Grid() const { return WholeGrid; }
  bool Loaded(std::size_t block) const { return !Data[block].empty(); }
  /// Block's volume; its values only once Loaded.
  const ScalarVolume& Volume(std::size_t block) const { return Volumes[block]; }
  /// Reads block's brick unless loaded; thread-safe for distinct blocks.
  /// Returns the bytes read (0 when it was loaded already).
  std::uint64_t Load(std::size_t block);
  const BrickFileReader& File() const { return *Reader; }

private:
  std::shared_ptr<const BrickFileReader> Reader;
  VolumeBlocks Metadata;
  ScalarVolume WholeGrid;
  std::vector<ScalarVolume> Volumes;
  std::vector<std::vector<float>> Data;
  std::vector<std::size_t> Brick; ///< per block: the file's brick index
};

} // namespace raysuite::tv
