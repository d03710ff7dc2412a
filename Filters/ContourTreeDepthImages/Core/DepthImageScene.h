// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "ContourTreeSegmentation.h"
#include "LayeredDepthRenderer.h"

#include "LdiBundle.h"

#include <array>
#include <memory>
#include <vector>

namespace raysuite::ctdi
{

/// Where a block of grid points lies in the whole grid (SegmentedVolume).
struct BlockPlacement
{
  std::array<std::int64_t, 3> Dims{ 0, 0, 0 };      ///< the block's points (a zero: empty)
  std::array<std::int64_t, 3> Offset{ 0, 0, 0 };    ///< its first point in the whole grid
  std::array<std::int64_t, 3> WholeDims{ 0, 0, 0 }; ///< the whole grid's points
  std::int64_t VertexCount() const { return Dims[0] * Dims[1] * Dims[2]; }
};

/// A segmentation ready to be rendered into depth images and stored: the
/// kept branches in depth-first order (the bundle's branch list, whose
/// positions the fragments carry), every vertex's position in it, and the
/// renderer. In situ this is all a simulation needs after the segmentation:
///   DepthImageScene scene(segmentation, grid, values, origin, spacing);
///   ldi::TimeStep step{ time, scene.Branches(), { scene.Render(camera, {}) } };
/// The segmentation must outlive the scene (its vertex map is read in place).
class DepthImageScene
{
public:
  template <typename T>
  DepthImageScene(const ContourTreeSegmentation& segmentation, const GridTopology& grid,
    const T* values, const std::array<double, 3>& origin, const std::array<double, 3>& spacing)
    : DepthImageScene(
        segmentation, grid, Floats(values, std::size_t(grid.VertexCount())), origin, spacing)
  {
  }
  DepthImageScene(const ContourTreeSegmentation& segmentation, const GridTopology& grid,
    std::vector<float> values, const std::array<double, 3>& origin,
    const std::array<double, 3>& spacing);
  /// One block of a distributed volume: the segmentation's VertexArc and
  /// the values are the block's points; the tree and branches are global;
  /// origin is the whole grid's first point. RenderBlock renders the block.
  DepthImageScene(const ContourTreeSegmentation& segmentation, const BlockPlacement& block,
    std::vector<float> values, const std::array<double, 3>& origin,
    const std::array<double, 3>& spacing);

  // The renderer points into the members: the scene stays where it is.
  DepthImageScene(const DepthImageScene&) = delete;
  DepthImageScene& operator=(const DepthImageScene&) = delete;

  const std::vector<ldi::Branch>& Branches() const { return StoredBranches; }
  /// Position in Branches() of a branch id of the segmentation (after
  /// simplification), -1 if it was discarded.
  std::int64_t PositionOf(std::uint32_t branchId) const { return Position[branchId]; }

  ldi::View Render(const ldi::Camera& camera, const RenderOptions& options,
    RenderCounters* counters = nullptr, const std::function<void(double)>& progress = {}) const
  {
    return Renderer->Render(camera, options, counters, progress);
  }
  /// The block's fragments, entry[pixel] marking where the first one is the
  /// ray's entry into the block (see LayeredDepthRenderer::RenderBlock).
  ldi::View RenderBlock(const ldi::Camera& camera, const RenderOptions& options,
    std::vector<std::uint8_t>& entry, RenderCounters* counters = nullptr,
    const std::function<void(double)>& progress = {}) const
  {
    return Renderer->RenderBlock(camera, options, entry, counters, progress);
  }

private:
  template <typename T>
  static std::vector<float> Floats(const T* values, std::size_t n)
  {
    return std::vector<float>(values, values + n);
  }
  std::vector<float> Values;
  std::vector<std::uint32_t> VertexBranch;
  std::vector<ldi::Branch> StoredBranches;
  std::vector<std::int64_t> Position;
  SegmentedVolume Volume;
  std::unique_ptr<MonotonePathLocator> Locator;
  std::unique_ptr<LayeredDepthRenderer> Renderer;
};

} // namespace raysuite::ctdi
