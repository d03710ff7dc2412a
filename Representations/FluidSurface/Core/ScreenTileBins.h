// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

namespace raysuite::fluid
{

class FluidSurfaceRayCaster;

/// The kernels in front-to-back order per tile of the image, for the first
/// (offset-culled) pass of primary rays: all of them start on the near
/// plane and go through the eye (or share one direction), so one list per
/// tile replaces a BVH traversal per pixel. A ray walks its tile's list
/// until the lower bound of the entries passes the culled end; a pixel
/// whose tile holds nothing misses the fluid without any work.
///
/// Conservative by construction: an entry's pixel rectangle holds the
/// projection of the kernel's ellipsoid (its box's where the ellipsoid
/// reaches behind the eye), grown by more than rounding, and its key is at
/// most the distance along any pixel ray to the kernel's box, so the walk
/// finds the candidates the Embree pass finds.
///
/// Kept from view to view (by the mapper), a rebuild reuses the memory of
/// the last one.
class ScreenTileBins
{
public:
  /// One kernel in one tile: 16 bytes, so a walk over entries that do not
  /// cover the pixel costs a few compares each.
  struct Entry
  {
    float Key;                   ///< lower bound of the distance to the box, minus the base
    std::uint32_t Kernel;        ///< index in the caster
    std::int16_t X0, X1, Y0, Y1; ///< pixels (inclusive) whose rays may meet the box
  };

  /// Bins the caster's kernels for the view worldToNdc (row-major, OpenGL
  /// convention) at width x height. Returns false, and holds nothing, when
  /// the view cannot be binned (kernels straddling the eye plane, an image
  /// too large for 16-bit pixel indices): callers then use Embree.
  bool Build(const FluidSurfaceRayCaster& caster, const double worldToNdc[16], int width,
    int height, int tileSize);

  bool IsValid() const { return this->Valid; }
  /// Holds nothing (keeping the memory for the next Build).
  void Discard() { this->Valid = false; }
  const Entry* Begin(int i, int j) const
  {
    return this->Entries.get() + this->Offsets[this->Tile(i, j)];
  }
  const Entry* End(int i, int j) const
  {
    return this->Entries.get() + this->Offsets[this->Tile(i, j) + 1];
  }
  /// What to subtract from an entry's key to bound the entry distance of
  /// a kernel along the pixel ray that starts at origin (world).
  double Shift(const double origin[3]) const;
  std::size_t GetNumberOfEntries() const
  {
    return this->Offsets.empty() ? 0 : this->Offsets.back();
  }
  /// Kernels in every tile: their box reaches behind the eye plane.
  std::size_t GetNumberOfStraddling() const { return this->Straddling; }

private:
  std::size_t Tile(int i, int j) const
  {
    return std::size_t(j / this->TileSize) * std::size_t(this->TilesX) +
      std::size_t(i / this->TileSize);
  }

  // The phases of Build. Eye or Direction from the view; false where it
  // has neither.
  bool LocateViewer(const double worldToNdc[16]);
  /// Binning: each kernel's key and pixel rectangle.
  void BinKernels(
    const FluidSurfaceRayCaster& caster, const double worldToNdc[16], int width, int height);
  /// Order: the visible kernels front to back, KeyBase, Straddling; false
  /// where too many straddle the eye plane.
  bool SortVisible();
  /// Offsets and Entries: each tile's list; false where they overflow.
  bool FillTiles(int width, int height, int tileSize);

  /// A kernel's key and pixel rectangle while the lists are built.
  struct Binned
  {
    double Key = 0.0;
    int X0 = 0, X1 = -1, Y0 = 0, Y1 = -1; // empty: not seen
    bool Straddles = false;
  };

  bool Valid = false;
  bool Perspective = true;
  double Eye[3] = { 0.0, 0.0, 0.0 };       ///< perspective: where all rays meet
  double Direction[3] = { 0.0, 0.0, 1.0 }; ///< parallel: the rays' common direction
  std::size_t Straddling = 0;
  double KeyBase = 0.0; ///< keys are relative to it (floats near the scene, not the origin)
  int TileSize = 8, TilesX = 0, TilesY = 0;
  std::vector<std::uint32_t> Offsets; ///< per tile, into Entries (one more than tiles)
  std::unique_ptr<Entry[]> Entries;
  std::size_t EntryCapacity = 0;
  // Scratch of Build, kept so that the next view's build reuses its pages.
  std::vector<Binned> Binning;
  std::vector<Entry> Order;
  std::vector<std::uint32_t> Cursor;
};

} // namespace raysuite::fluid
