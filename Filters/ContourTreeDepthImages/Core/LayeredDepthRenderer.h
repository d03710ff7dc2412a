// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "MonotonePathLocator.h"

#include "LdiBundle.h"

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

namespace raysuite::ctdi
{

/// A segmented volume as the depth-image renderer reads it: the field, each
/// vertex's branch (its position in the stored branch list) and its position
/// in the contour tree (ContourTree::VertexArc encoding), and the tree.
struct SegmentedVolume
{
  std::array<std::int64_t, 3> Dims{ 0, 0, 0 };
  std::array<double, 3> Origin{ 0, 0, 0 }, Spacing{ 1, 1, 1 };
  /// A block of a larger grid: Dims are the block's points, Offset the
  /// index of its first point in the whole grid, WholeDims the whole grid's
  /// (all zero: the block is the whole grid). Origin is the whole grid's
  /// first point. Rays are clipped to the block's box; the sample lattice,
  /// the entry face and the depth range stay the whole grid's, so blocks
  /// rendered apart and merged (FragmentMerge) give the whole grid's image.
  std::array<std::int64_t, 3> Offset{ 0, 0, 0 }, WholeDims{ 0, 0, 0 };
  const float* Values = nullptr;
  const std::uint32_t* VertexBranch = nullptr;
  const std::uint32_t* VertexArc = nullptr;
  std::vector<std::uint32_t> SuperarcBranch, SupernodeBranch; ///< stored branch positions
};

struct RenderOptions
{
  std::uint32_t MaximumLayers = 64; ///< fragments per pixel at most
  double SubCellStep = 0.25;        ///< sampling step in inhomogeneous cells, in cells
  bool StoreScalars = false;
  /// Record where the ray enters the volume into the root branch (the
  /// region around everything): the volume's box rather than a boundary
  /// between regions, and most of a bundle's fragments when on.
  bool RootEntryFragments = false;
  /// Skip bricks of 8^3 cells that lie in one branch in one step.
  bool SkipUniformBricks = true;
};

/// What a render did, so tests can prove work is skipped.
struct RenderCounters
{
  std::uint64_t Rays = 0, RaysHittingVolume = 0, CellsVisited = 0, HomogeneousCells = 0,
                BricksSkipped = 0, Samples = 0, TreeWalks = 0, Fragments = 0;

  /// Adds every counter of other (a thread's share of a render).
  RenderCounters& operator+=(const RenderCounters& other)
  {
    this->Rays += other.Rays;
    this->RaysHittingVolume += other.RaysHittingVolume;
    this->CellsVisited += other.CellsVisited;
    this->HomogeneousCells += other.HomogeneousCells;
    this->BricksSkipped += other.BricksSkipped;
    this->Samples += other.Samples;
    this->TreeWalks += other.TreeWalks;
    this->Fragments += other.Fragments;
    return *this;
  }
};

/// Layered depth images of a contour-tree segmentation (thesis 4.5): every
/// pixel's ray is traversed cell by cell (3D-DDA); a cell whose eight
/// corners share a branch is taken whole, other cells are sampled uniformly
/// and each sample's branch found on the monotone path through it. Every
/// change of branch along the ray is a fragment (depth, branch, normal from
/// the field gradient, optionally the value), front to back.
class LayeredDepthRenderer
{
public:
  LayeredDepthRenderer(const SegmentedVolume& volume, const MonotonePathLocator& locator);

  /// Renders one view; camera.Near/Far are set to the depth range of the
  /// volume along the rays. progress(fraction) is called from one thread.
  ldi::View Render(ldi::Camera camera, const RenderOptions& options,
    RenderCounters* counters = nullptr, const std::function<void(double)>& progress = {}) const;

  /// Renders the block's part of every ray. entry[pixel] is 1 where the
  /// pixel's first fragment is where its ray enters this block (not the
  /// whole grid): the branch the ray is in there, recorded whatever the ray
  /// held before, so the merge keeps it only where that branch differs from
  /// the previous block's last fragment. Such a pixel may hold up to
  /// MaximumLayers + 1 fragments (the merge truncates).
  ldi::View RenderBlock(ldi::Camera camera, const RenderOptions& options,
    std::vector<std::uint8_t>& entry, RenderCounters* counters = nullptr,
    const std::function<void(double)>& progress = {}) const;

private:
  const SegmentedVolume& Volume;
  const MonotonePathLocator& Locator;
  std::vector<std::uint32_t> CellBranch; ///< branch of a homogeneous cell, or Mixed
  static constexpr std::uint32_t Mixed = UINT32_MAX;
  static constexpr std::int64_t Brick = 8; ///< cells per brick edge
  std::array<std::int64_t, 3> Bricks{ 0, 0, 0 };
  std::vector<std::uint32_t> BrickBranch; ///< branch of a uniform brick, or Mixed

  std::array<std::int64_t, 3> Whole{ 0, 0, 0 }; ///< the whole grid's points

  struct Ray;
  class RayWalk; // one ray's cells (LayeredDepthRenderer.cpp)
  /// Returns true where the first fragment is an entry into a block.
  bool Trace(const Ray& ray, const RenderOptions& options, std::vector<float>& depth,
    std::vector<std::uint32_t>& branch, std::vector<float>& normal, std::vector<float>& scalar,
    RenderCounters& counters) const;
  ldi::View RenderImpl(ldi::Camera camera, const RenderOptions& options,
    std::vector<std::uint8_t>* entry, RenderCounters* counters,
    const std::function<void(double)>& progress) const;
  std::uint32_t BranchAt(const std::int64_t cell[3], const double local[3], double& value) const;
  void Gradient(const std::int64_t cell[3], const double local[3], float g[3]) const;
};

} // namespace raysuite::ctdi
