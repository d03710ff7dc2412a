// SPDX-License-Identifier: BSD-3-Clause
#include "LayeredDepthRenderer.h"

#include "NormalEncoding.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>

namespace raysuite::ctdi
{

struct LayeredDepthRenderer::Ray
{
  double Origin[3], Direction[3];
};

namespace
{
constexpr double Infinity = std::numeric_limits<double>::infinity();

double Lerp(double a, double b, double t)
{
  return a + (b - a) * t;
}
} // namespace

LayeredDepthRenderer::LayeredDepthRenderer(
  const SegmentedVolume& volume, const MonotonePathLocator& locator)
  : Volume(volume)
  , Locator(locator)
{
  const auto& d = volume.Dims;
  const bool block =
    volume.WholeDims[0] != 0 || volume.WholeDims[1] != 0 || volume.WholeDims[2] != 0;
  Whole = block ? volume.WholeDims : d;
  const bool empty = block && (d[0] < 1 || d[1] < 1 || d[2] < 1);
  if (!empty &&
    (d[0] < 1 || d[1] < 1 || d[2] < 1 || !volume.Values || !volume.VertexBranch ||
      !volume.VertexArc))
    throw std::invalid_argument("segmented volume is incomplete");
  for (int a = 0; a < 3; ++a)
    if (Whole[a] < 1 || volume.Offset[a] < 0 || (!empty && volume.Offset[a] + d[a] > Whole[a]))
      throw std::invalid_argument("the block lies outside the whole grid");
  for (int a = 0; a < 3; ++a)
    if (!(volume.Spacing[a] > 0) || !std::isfinite(volume.Spacing[a]) ||
      !std::isfinite(volume.Origin[a]))
      throw std::invalid_argument("volume spacing must be positive and finite");
  if (d[0] < 2 || d[1] < 2 || d[2] < 2)
    return; // no cells: a flat grid (or an empty block) has no volume to render
  const std::int64_t cx = d[0] - 1, cy = d[1] - 1, cz = d[2] - 1;
  CellBranch.resize(std::size_t(cx * cy * cz));
  tbb::parallel_for(std::int64_t(0), cz,
    [&](std::int64_t k)
    {
      const std::uint32_t* b = volume.VertexBranch;
      for (std::int64_t j = 0; j < cy; ++j)
        for (std::int64_t i = 0; i < cx; ++i)
        {
          const std::int64_t v = i + d[0] * (j + d[1] * k);
          const std::int64_t corner[8] = { v, v + 1, v + d[0], v + d[0] + 1, v + d[0] * d[1],
            v + d[0] * d[1] + 1, v + d[0] * d[1] + d[0], v + d[0] * d[1] + d[0] + 1 };
          std::uint32_t branch = b[corner[0]];
          for (int c = 1; c < 8 && branch != Mixed; ++c)
            if (b[corner[c]] != branch)
              branch = Mixed;
          CellBranch[std::size_t(i + cx * (j + cy * k))] = branch;
        }
    });
  // Bricks of Brick^3 cells whose cells all share one branch.
  Bricks = { (cx + Brick - 1) / Brick, (cy + Brick - 1) / Brick, (cz + Brick - 1) / Brick };
  BrickBranch.resize(std::size_t(Bricks[0] * Bricks[1] * Bricks[2]));
  tbb::parallel_for(std::int64_t(0), Bricks[2],
    [&](std::int64_t bk)
    {
      for (std::int64_t bj = 0; bj < Bricks[1]; ++bj)
        for (std::int64_t bi = 0; bi < Bricks[0]; ++bi)
        {
          std::uint32_t branch =
            CellBranch[std::size_t(bi * Brick + cx * (bj * Brick + cy * bk * Brick))];
          for (std::int64_t k = bk * Brick; k < std::min(cz, (bk + 1) * Brick) && branch != Mixed;
               ++k)
            for (std::int64_t j = bj * Brick; j < std::min(cy, (bj + 1) * Brick) && branch != Mixed;
                 ++j)
              for (std::int64_t i = bi * Brick; i < std::min(cx, (bi + 1) * Brick); ++i)
                if (CellBranch[std::size_t(i + cx * (j + cy * k))] != branch)
                {
                  branch = Mixed;
                  break;
                }
          BrickBranch[std::size_t(bi + Bricks[0] * (bj + Bricks[1] * bk))] = branch;
        }
    });
}

std::uint32_t LayeredDepthRenderer::BranchAt(
  const std::int64_t cell[3], const double l[3], double& value) const
{
  const auto& d = Volume.Dims;
  const auto& off = Volume.Offset;
  const std::int64_t v =
    (cell[0] - off[0]) + d[0] * ((cell[1] - off[1]) + d[1] * (cell[2] - off[2]));
  const std::int64_t sx = 1, sy = d[0], sz = d[0] * d[1];
  auto f = [&](int x, int y, int z) { return double(Volume.Values[v + x * sx + y * sy + z * sz]); };
  auto face = [&](int x, double y, double z)
  { return Lerp(Lerp(f(x, 0, 0), f(x, 1, 0), y), Lerp(f(x, 0, 1), f(x, 1, 1), y), z); };
  const double fx0 = face(0, l[1], l[2]), fx1 = face(1, l[1], l[2]);
  value = Lerp(fx0, fx1, l[0]);
  // Along each axis the trilinear interpolant is linear: walking x, then y
  // on that face, then z on that edge, towards larger values reaches a corner
  // above the sample, towards smaller ones a corner below: a monotone path.
  auto corner = [&](bool upwards)
  {
    const int x = (fx1 >= fx0) == upwards ? 1 : 0;
    const double y0 = Lerp(f(x, 0, 0), f(x, 0, 1), l[2]), y1 = Lerp(f(x, 1, 0), f(x, 1, 1), l[2]);
    const int y = (y1 >= y0) == upwards ? 1 : 0;
    const int z = (f(x, y, 1) >= f(x, y, 0)) == upwards ? 1 : 0;
    return std::uint32_t(v + x * sx + y * sy + z * sz);
  };
  const std::uint32_t up = corner(true), down = corner(false);
  const std::uint32_t bu = Volume.VertexBranch[up], bd = Volume.VertexBranch[down];
  if (bu == bd)
    return bu; // the tree path between two vertices of a region stays in it
  const std::uint32_t at = Locator.Locate(Volume.VertexArc[up], Volume.VertexArc[down], value,
    Volume.SuperarcBranch.data(), Volume.SupernodeBranch.data(), bd);
  return (at & MonotonePathLocator::Supernode)
    ? Volume.SupernodeBranch[at & ~MonotonePathLocator::Supernode]
    : Volume.SuperarcBranch[at];
}

void LayeredDepthRenderer::Gradient(const std::int64_t cell[3], const double l[3], float g[3]) const
{
  const auto& d = Volume.Dims;
  const auto& off = Volume.Offset;
  const std::int64_t v =
    (cell[0] - off[0]) + d[0] * ((cell[1] - off[1]) + d[1] * (cell[2] - off[2]));
  auto f = [&](int x, int y, int z)
  { return double(Volume.Values[v + x + y * d[0] + z * d[0] * d[1]]); };
  auto bilerp = [](double a, double b, double c, double e, double s, double t)
  { return Lerp(Lerp(a, b, s), Lerp(c, e, s), t); };
  const double gx = bilerp(f(1, 0, 0), f(1, 1, 0), f(1, 0, 1), f(1, 1, 1), l[1], l[2]) -
    bilerp(f(0, 0, 0), f(0, 1, 0), f(0, 0, 1), f(0, 1, 1), l[1], l[2]);
  const double gy = bilerp(f(0, 1, 0), f(1, 1, 0), f(0, 1, 1), f(1, 1, 1), l[0], l[2]) -
    bilerp(f(0, 0, 0), f(1, 0, 0), f(0, 0, 1), f(1, 0, 1), l[0], l[2]);
  const double gz = bilerp(f(0, 0, 1), f(1, 0, 1), f(0, 1, 1), f(1, 1, 1), l[0], l[1]) -
    bilerp(f(0, 0, 0), f(1, 0, 0), f(0, 1, 0), f(1, 1, 0), l[0], l[1]);
  g[0] = float(gx / Volume.Spacing[0]);
  g[1] = float(gy / Volume.Spacing[1]);
  g[2] = float(gz / Volume.Spacing[2]);
}

/// One ray's walk through the block's cells (LayeredDepthRenderer::Trace):
/// its current cell and next crossings, the branch it is in, and the
/// fragments it has emitted into the row's arrays.
class LayeredDepthRenderer::RayWalk
{
public:
  RayWalk(const LayeredDepthRenderer& r, const Ray& ray, const RenderOptions& options,
    std::vector<float>& depth, std::vector<std::uint32_t>& branch, std::vector<float>& normal,
    std::vector<float>& scalar, RenderCounters& counters)
    : R(r)
    , V(r.Volume)
    , O(ray.Origin)
    , Dir(ray.Direction)
    , Options(options)
    , Depth(depth)
    , Branch(branch)
    , Normal(normal)
    , Scalar(scalar)
    , Counters(counters)
  {
  }

  /// Where the ray enters and leaves a box of grid points [first, last]:
  /// false when it misses; axis: of the entry face (-1: starts inside).
  bool Clip(const std::int64_t* first, const std::int64_t* last, double& tIn, double& tOut,
    int& axis) const;
  /// Walks [tEnter, tExit) of the block from the whole grid's entry at
  /// tEnterWhole (through the face of enterAxis); the fragments' count.
  std::size_t Walk(double tEnter, double tExit, double tEnterWhole, int enterAxis, bool entryBlock);

private:
  /// Cell and next crossings at ray parameter t (at entry, and after a brick jump).
  void Locate(double t);
  std::size_t CellIndex() const
  {
    const auto& d = V.Dims;
    const auto& off = V.Offset;
    return std::size_t(
      (Cell[0] - off[0]) + (d[0] - 1) * ((Cell[1] - off[1]) + (d[1] - 1) * (Cell[2] - off[2])));
  }
  void Local(double t, double l[3]) const
  {
    for (int a = 0; a < 3; ++a)
      l[a] =
        std::clamp((O[a] + t * Dir[a] - V.Origin[a]) / V.Spacing[a] - double(Cell[a]), 0.0, 1.0);
  }
  /// A fragment of branch b at t.
  void Emit(double t, std::uint32_t b, const double l[3], double value);
  /// In a uniform brick: its fragment, and tIn past its far face; false
  /// where the ray leaves the block there. Not in one: Uniform false.
  bool CrossBrick(double& tIn, double tExit, bool& uniform);
  /// The fragments of the current cell, [tIn, tOut).
  void CrossCell(double tIn, double tOut, double tEnterWhole, std::uint64_t& k);

  const LayeredDepthRenderer& R;
  const SegmentedVolume& V;
  const double* O;
  const double* Dir;
  const RenderOptions& Options;
  std::vector<float>& Depth;
  std::vector<std::uint32_t>& Branch;
  std::vector<float>& Normal;
  std::vector<float>& Scalar;
  RenderCounters& Counters;

  std::int64_t Cell[3] = {}, Step[3] = {};
  double TNext[3] = {}, TDelta[3] = {};
  double MinSpacing = 0, SampleStep = 0;
  double Lo[3] = {}, Hi[3] = {}; ///< the block's box
  std::uint32_t Current = Mixed;
  std::size_t Fragments = 0, MaximumLayers = 0;
  bool First = false;
  int EnterAxis = -1;
};

bool LayeredDepthRenderer::RayWalk::Clip(
  const std::int64_t* first, const std::int64_t* last, double& tIn, double& tOut, int& axis) const
{
  tIn = 0, tOut = Infinity, axis = -1;
  for (int a = 0; a < 3; ++a)
  {
    const double l = V.Origin[a] + V.Spacing[a] * double(first[a]);
    const double h = V.Origin[a] + V.Spacing[a] * double(last[a]);
    if (Dir[a] == 0)
    {
      if (O[a] < l || O[a] > h)
        return false;
      continue;
    }
    double t0 = (l - O[a]) / Dir[a], t1 = (h - O[a]) / Dir[a];
    if (t0 > t1)
      std::swap(t0, t1);
    if (t0 > tIn)
    {
      tIn = t0;
      axis = a;
    }
    tOut = std::min(tOut, t1);
  }
  return tOut > tIn;
}

void LayeredDepthRenderer::RayWalk::Locate(double t)
{
  const auto& d = V.Dims;
  const auto& off = V.Offset;
  for (int a = 0; a < 3; ++a)
  {
    const double p = O[a] + t * Dir[a];
    Cell[a] = std::clamp(
      std::int64_t(std::floor((p - V.Origin[a]) / V.Spacing[a])), off[a], off[a] + d[a] - 2);
    Step[a] = Dir[a] > 0 ? 1 : -1;
    if (Dir[a] == 0)
    {
      TNext[a] = TDelta[a] = Infinity;
      continue;
    }
    const double boundary = V.Origin[a] + V.Spacing[a] * double(Cell[a] + (Dir[a] > 0 ? 1 : 0));
    TNext[a] = std::max(t, (boundary - O[a]) / Dir[a]);
    TDelta[a] = V.Spacing[a] / std::abs(Dir[a]);
  }
}

void LayeredDepthRenderer::RayWalk::Emit(double t, std::uint32_t b, const double l[3], double value)
{
  float g[3];
  if (First && EnterAxis >= 0)
  {
    // Entering through the volume's face: its normal shades the boundary.
    g[0] = g[1] = g[2] = 0;
    g[EnterAxis] = Dir[EnterAxis] > 0 ? -1.f : 1.f;
  }
  else
    R.Gradient(Cell, l, g);
  float len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  if (!(len > 0) || !std::isfinite(len))
  {
    g[0] = float(-Dir[0]), g[1] = float(-Dir[1]), g[2] = float(-Dir[2]);
    len = 1;
  }
  if (g[0] * Dir[0] + g[1] * Dir[1] + g[2] * Dir[2] > 0)
    len = -len; // face the camera
  for (int a = 0; a < 3; ++a)
    Normal.push_back(g[a] / len);
  Depth.push_back(float(t));
  Branch.push_back(b);
  if (Options.StoreScalars)
    Scalar.push_back(float(value));
  Current = b;
  First = false;
  ++Fragments;
}

bool LayeredDepthRenderer::RayWalk::CrossBrick(double& tIn, double tExit, bool& uniform)
{
  const auto& d = V.Dims;
  const auto& off = V.Offset;
  const std::int64_t b[3] = { (Cell[0] - off[0]) / Brick, (Cell[1] - off[1]) / Brick,
    (Cell[2] - off[2]) / Brick };
  const std::uint32_t bb =
    R.BrickBranch[std::size_t(b[0] + R.Bricks[0] * (b[1] + R.Bricks[1] * b[2]))];
  uniform = bb != Mixed;
  if (!uniform)
    return true;
  if (bb != Current)
  {
    double l[3], value;
    Local(tIn, l);
    R.BranchAt(Cell, l, value);
    Emit(tIn, bb, l, value);
  }
  // Leave the brick: the nearest of its far faces along the ray.
  double tOutBrick = tExit;
  for (int a = 0; a < 3; ++a)
    if (Dir[a] != 0)
    {
      const std::int64_t face =
        off[a] + std::clamp((b[a] + (Dir[a] > 0 ? 1 : 0)) * Brick, std::int64_t(0), d[a] - 1);
      tOutBrick = std::min(tOutBrick, (V.Origin[a] + V.Spacing[a] * double(face) - O[a]) / Dir[a]);
    }
  ++Counters.BricksSkipped;
  if (tOutBrick >= tExit)
    return false;
  tIn = std::max(tOutBrick, tIn);
  // Step just past the face into the next brick.
  Locate(tIn + 1e-9 * (1 + std::abs(tIn)) * MinSpacing);
  bool inside = true;
  for (int a = 0; a < 3; ++a)
  {
    const double p = O[a] + (tIn + 1e-9 * (1 + std::abs(tIn)) * MinSpacing) * Dir[a];
    inside = inside && p >= Lo[a] && p <= Hi[a];
  }
  return inside;
}

void LayeredDepthRenderer::RayWalk::CrossCell(
  double tIn, double tOut, double tEnterWhole, std::uint64_t& k)
{
  ++Counters.CellsVisited;
  const std::uint32_t cb = R.CellBranch[CellIndex()];
  if (cb != Mixed)
  {
    ++Counters.HomogeneousCells;
    if (cb != Current)
    {
      double l[3];
      Local(tIn, l);
      double value;
      R.BranchAt(Cell, l, value);
      Emit(tIn, cb, l, value);
    }
    return;
  }
  if (First)
  {
    double l[3], value;
    Local(tIn, l);
    ++Counters.Samples;
    // BranchAt sets value: call it before value is read as an argument.
    const std::uint32_t b = R.BranchAt(Cell, l, value);
    Emit(tIn, b, l, value);
  }
  // Samples on one lattice along the whole ray.
  if (double(k) * SampleStep + tEnterWhole < tIn)
    k = std::uint64_t(std::ceil((tIn - tEnterWhole) / SampleStep));
  for (double t = tEnterWhole + double(k) * SampleStep; t < tOut && Fragments < MaximumLayers;
       t = tEnterWhole + double(++k) * SampleStep)
  {
    double l[3], value;
    Local(t, l);
    ++Counters.Samples;
    const std::uint32_t b = R.BranchAt(Cell, l, value);
    if (b != Current)
    {
      ++Counters.TreeWalks;
      Emit(t, b, l, value);
    }
  }
}

std::size_t LayeredDepthRenderer::RayWalk::Walk(
  double tEnter, double tExit, double tEnterWhole, int enterAxis, bool entryBlock)
{
  const auto& d = V.Dims;
  const auto& off = V.Offset;
  EnterAxis = enterAxis;
  MaximumLayers = std::size_t(Options.MaximumLayers) + (entryBlock ? 0 : 1);
  for (int a = 0; a < 3; ++a)
  {
    Lo[a] = V.Origin[a] + V.Spacing[a] * double(off[a]);
    Hi[a] = V.Origin[a] + V.Spacing[a] * double(off[a] + d[a] - 1);
  }
  Locate(tEnter);
  MinSpacing = std::min({ V.Spacing[0], V.Spacing[1], V.Spacing[2] });
  SampleStep = std::max(1e-6, Options.SubCellStep) * MinSpacing;
  First = entryBlock;
  double tIn = tEnter;
  std::uint64_t k = 0; // sample lattice index along the ray
  if (entryBlock && !Options.RootEntryFragments)
  {
    // Entering the root branch (the region around everything) is the
    // volume's box, not a boundary between regions: it is not recorded.
    double l[3], value;
    Local(tIn, l);
    const std::uint32_t cb = R.CellBranch[CellIndex()];
    if ((cb != Mixed ? cb : R.BranchAt(Cell, l, value)) == 0)
    {
      Current = 0;
      First = false;
    }
  }
  while (Fragments < MaximumLayers)
  {
    if (Options.SkipUniformBricks)
    {
      bool uniform = false;
      if (!CrossBrick(tIn, tExit, uniform))
        break;
      if (uniform)
        continue;
    }
    const double tOut = std::min({ TNext[0], TNext[1], TNext[2], tExit });
    CrossCell(tIn, tOut, tEnterWhole, k);
    if (tOut >= tExit)
      break;
    const int axis =
      TNext[0] <= TNext[1] ? (TNext[0] <= TNext[2] ? 0 : 2) : (TNext[1] <= TNext[2] ? 1 : 2);
    Cell[axis] += Step[axis];
    if (Cell[axis] < off[axis] || Cell[axis] > off[axis] + d[axis] - 2)
      break;
    tIn = TNext[axis];
    TNext[axis] += TDelta[axis];
  }
  return Fragments;
}

bool LayeredDepthRenderer::Trace(const Ray& ray, const RenderOptions& options,
  std::vector<float>& depth, std::vector<std::uint32_t>& branch, std::vector<float>& normal,
  std::vector<float>& scalar, RenderCounters& counters) const
{
  ++counters.Rays;
  if (CellBranch.empty())
    return false;
  const auto& d = Volume.Dims;
  const auto& off = Volume.Offset;
  RayWalk walk(*this, ray, options, depth, branch, normal, scalar, counters);
  // The whole grid decides the entry face, the sample lattice and whether
  // this block holds the ray's entry; the block clips the traversal.
  const std::int64_t zero[3] = { 0, 0, 0 },
                     wholeLast[3] = { Whole[0] - 1, Whole[1] - 1, Whole[2] - 1 };
  const std::int64_t blockLast[3] = { off[0] + d[0] - 1, off[1] + d[1] - 1, off[2] + d[2] - 1 };
  double tEnterWhole, tExitWhole, tEnter, tExit;
  int enterAxis, blockAxis;
  if (!walk.Clip(zero, wholeLast, tEnterWhole, tExitWhole, enterAxis))
    return false;
  const bool isWhole = off[0] == 0 && off[1] == 0 && off[2] == 0 && d[0] == Whole[0] &&
    d[1] == Whole[1] && d[2] == Whole[2];
  if (isWhole)
    tEnter = tEnterWhole, tExit = tExitWhole;
  else if (!walk.Clip(off.data(), blockLast, tEnter, tExit, blockAxis))
    return false;
  ++counters.RaysHittingVolume;
  // A block the ray enters inside the grid starts in the branch the ray was
  // in: its first fragment is recorded and marked, the merge decides.
  const bool entryBlock = tEnter == tEnterWhole;
  const std::size_t fragments = walk.Walk(tEnter, tExit, tEnterWhole, enterAxis, entryBlock);
  counters.Fragments += fragments;
  return !entryBlock && fragments > 0;
}

ldi::View LayeredDepthRenderer::Render(ldi::Camera camera, const RenderOptions& options,
  RenderCounters* counters, const std::function<void(double)>& progress) const
{
  return RenderImpl(camera, options, nullptr, counters, progress);
}

ldi::View LayeredDepthRenderer::RenderBlock(ldi::Camera camera, const RenderOptions& options,
  std::vector<std::uint8_t>& entry, RenderCounters* counters,
  const std::function<void(double)>& progress) const
{
  return RenderImpl(camera, options, &entry, counters, progress);
}

ldi::View LayeredDepthRenderer::RenderImpl(ldi::Camera camera, const RenderOptions& options,
  std::vector<std::uint8_t>* entry, RenderCounters* counters,
  const std::function<void(double)>& progress) const
{
  if (camera.Width < 1 || camera.Height < 1)
    throw std::invalid_argument("image size must be at least 1 x 1");
  if (options.MaximumLayers < 1)
    throw std::invalid_argument("at least one layer per pixel is needed");
  const ldi::CameraFrame frame = ldi::ComputeCameraFrame(camera);
  const PixelCamera rays = ldi::PixelCameraOf(camera);
  const PixelCamera::Frame rayFrame = rays.MakeFrame(); // throws for a degenerate camera
  const double* forward = rayFrame.Forward;
  const int w = camera.Width, h = camera.Height;

  struct Row
  {
    std::vector<std::uint32_t> Counts;
    std::vector<std::uint8_t> Entry;
    std::vector<float> Depth, Normal, Scalar;
    std::vector<std::uint32_t> Branch;
  };
  std::vector<Row> rows(static_cast<std::size_t>(h));
  std::mutex counterLock;
  RenderCounters total;
  std::atomic<int> rowsDone{ 0 };
  tbb::parallel_for(tbb::blocked_range<int>(0, h),
    [&](const tbb::blocked_range<int>& range)
    {
      RenderCounters mine;
      for (int y = range.begin(); y != range.end(); ++y)
      {
        Row& row = rows[std::size_t(y)];
        row.Counts.resize(std::size_t(w));
        if (entry)
          row.Entry.assign(std::size_t(w), 0);
        for (int x = 0; x < w; ++x)
        {
          Ray ray;
          rays.Ray(rayFrame, x, y, ray.Origin, ray.Direction);
          const std::size_t before = row.Depth.size();
          const bool entered =
            Trace(ray, options, row.Depth, row.Branch, row.Normal, row.Scalar, mine);
          if (entry && entered)
            row.Entry[std::size_t(x)] = 1;
          row.Counts[std::size_t(x)] = std::uint32_t(row.Depth.size() - before);
        }
        const int done = ++rowsDone;
        if (progress && done % 16 == 0 && y == range.begin())
          progress(double(done) / h);
      }
      std::lock_guard<std::mutex> lock(counterLock);
      total += mine;
    });
  if (counters)
    *counters = total;

  // Depth range: from the nearest point of the whole grid's box to its farthest corner.
  const auto& d = Whole;
  double nearest = Infinity, farthest = 0;
  double boxLo[3], boxHi[3];
  for (int a = 0; a < 3; ++a)
  {
    boxLo[a] = Volume.Origin[a];
    boxHi[a] = Volume.Origin[a] + Volume.Spacing[a] * double(d[a] - 1);
  }
  for (int c = 0; c < 8; ++c)
  {
    double dist2 = 0, along = 0;
    for (int a = 0; a < 3; ++a)
    {
      const double p = (c >> a & 1) ? boxHi[a] : boxLo[a];
      dist2 += (p - camera.Position[a]) * (p - camera.Position[a]);
      along += (p - camera.Position[a]) * forward[a];
    }
    farthest = std::max(farthest, camera.Parallel ? along : std::sqrt(dist2));
  }
  double gap2 = 0;
  for (int a = 0; a < 3; ++a)
  {
    const double q = std::clamp(camera.Position[a], boxLo[a], boxHi[a]) - camera.Position[a];
    gap2 += q * q;
  }
  nearest = camera.Parallel ? 0.0 : std::sqrt(gap2);
  if (camera.Parallel)
  {
    nearest = Infinity;
    for (int c = 0; c < 8; ++c)
    {
      double along = 0;
      for (int a = 0; a < 3; ++a)
        along += (((c >> a & 1) ? boxHi[a] : boxLo[a]) - camera.Position[a]) * forward[a];
      nearest = std::min(nearest, along);
    }
    nearest = std::max(0.0, nearest);
  }
  else
  {
    // A camera inside the box is at distance 0 from it, but a perspective
    // depth range must start in front of the eye: near 0 is a singular
    // projection (no depth buffer or clipping range can be built from it),
    // so readers refuse it. A millionth of the far distance clamps nothing
    // a ray can hit (fragments start at the first cell boundary) and costs
    // no 16-bit depth precision.
    nearest = std::max(nearest, farthest > 0 ? 1e-6 * farthest : 1e-9);
  }
  camera.Near = nearest;
  camera.Far = std::max(farthest, nearest + 1e-9 * (1 + nearest));

  ldi::View view;
  view.Cam = camera;
  view.Counts.reserve(std::size_t(w) * std::size_t(h));
  if (entry)
  {
    entry->clear();
    entry->reserve(std::size_t(w) * std::size_t(h));
  }
  std::size_t n = 0;
  for (const Row& row : rows)
    n += row.Depth.size();
  view.Depth.reserve(n);
  view.BranchIds.reserve(n);
  view.Normals.reserve(n);
  if (options.StoreScalars)
    view.Scalars.reserve(n);
  for (Row& row : rows)
  {
    view.Counts.insert(view.Counts.end(), row.Counts.begin(), row.Counts.end());
    if (entry)
      entry->insert(entry->end(), row.Entry.begin(), row.Entry.end());
    for (std::size_t f = 0; f < row.Depth.size(); ++f)
    {
      view.Depth.push_back(std::clamp(row.Depth[f], float(camera.Near), float(camera.Far)));
      view.BranchIds.push_back(row.Branch[f]);
      float cam[3];
      ldi::WorldToCameraNormal(frame, &row.Normal[3 * f], cam);
      view.Normals.push_back(ldi::EncodeNormal(cam));
    }
    view.Scalars.insert(view.Scalars.end(), row.Scalar.begin(), row.Scalar.end());
    row = Row();
  }
  return view;
}

} // namespace raysuite::ctdi
