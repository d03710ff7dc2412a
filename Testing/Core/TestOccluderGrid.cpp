// SPDX-License-Identifier: BSD-3-Clause
// The occluder grid of sort-last shadows: its ray walk against a plain
// slab test of every marked cube, what it marks and what it drops.
#include "OccluderGrid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace raysuite::fluid;

namespace
{
// Whether the ray meets the cube [lo, lo + size]^3 for t in [t0, t1]: the
// slab test, written out.
bool MeetsCube(
  const double o[3], const double d[3], double t0, double t1, const double lo[3], double size)
{
  for (int a = 0; a < 3; ++a)
  {
    if (d[a] == 0.0)
    {
      if (o[a] < lo[a] || o[a] > lo[a] + size)
      {
        return false;
      }
      continue;
    }
    double ta = (lo[a] - o[a]) / d[a], tb = (lo[a] + size - o[a]) / d[a];
    if (ta > tb)
    {
      std::swap(ta, tb);
    }
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}
} // namespace

TEST(OccluderGrid, WalksTheCellsASlabTestOfEachCubeFinds)
{
  const OccluderGrid::Box bounds{ -1.0, 1.0, -0.5, 0.5, 0.0, 0.75 };
  OccluderGrid grid;
  grid.Reset(bounds, 16);
  ASSERT_DOUBLE_EQ(grid.GetCellSize(), 0.125);
  ASSERT_EQ(grid.GetNumberOfCells(), 16u * 8u * 6u);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // About 5% of the cells marked, from points spread over the bounds.
  SurfaceKernels points;
  for (int i = 0; i < 40; ++i)
  {
    points.SphereCenter.insert(
      points.SphereCenter.end(), { -1.0 + 2.0 * u(random), -0.5 + u(random), 0.75 * u(random) });
    points.SphereRadius.push_back(0.01);
  }
  grid.MarkCentres(points, bounds);
  const std::size_t marked = grid.GetNumberOfMarkedCells();
  ASSERT_GT(marked, 15u);
  std::vector<std::array<double, 3>> cubes;
  for (std::size_t i = 0; i < points.GetNumberOfSpheres(); ++i)
  {
    std::array<double, 3> lo;
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = bounds[2 * a] +
        0.125 * std::floor((points.SphereCenter[3 * i + a] - bounds[2 * a]) / 0.125);
    }
    cubes.push_back(lo);
  }
  int hits = 0, rays = 2000;
  for (int r = 0; r < rays; ++r)
  {
    double o[3] = { -1.5 + 3.0 * u(random), -1.0 + 2.0 * u(random), -0.5 + 1.75 * u(random) };
    double d[3] = { u(random) - 0.5, u(random) - 0.5, r % 10 == 0 ? 0.0 : u(random) - 0.5 };
    const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (double& c : d)
    {
      c /= n;
    }
    const double t0 = 0.3 * u(random), t1 = t0 + 3.0 * u(random);
    bool expected = false;
    for (const auto& lo : cubes)
    {
      expected = expected || MeetsCube(o, d, t0, t1, lo.data(), 0.125);
    }
    EXPECT_EQ(grid.Occluded(o, d, t0, t1), expected) << "ray " << r;
    hits += expected;
  }
  EXPECT_GT(hits, rays / 20) << "the rays must hit cells often enough to test the walk";
  EXPECT_LT(hits, rays - rays / 20);
}

TEST(OccluderGrid, MarksOnlyItsBoxAndDropsWhatLiesInsideTheExactRegion)
{
  const OccluderGrid::Box bounds{ 0.0, 1.0, 0.0, 1.0, 0.0, 1.0 };
  OccluderGrid grid;
  grid.Reset(bounds, 10);
  SurfaceKernels k;
  k.Center = { 0.15, 0.15, 0.15, 0.85, 0.85, 0.85 };
  k.Coefficient = { 1.0, 1.0 };
  k.SphereCenter = { 0.55, 0.15, 0.15 };
  k.SphereRadius = { 0.05 };
  grid.MarkCentres(k, { 0.0, 0.6, 0.0, 1.0, 0.0, 1.0 }); // the second kernel is another box's
  EXPECT_EQ(grid.GetNumberOfMarkedCells(), 2u);
  const double o[3] = { 0.15, 0.15, -1.0 }, up[3] = { 0.0, 0.0, 1.0 };
  EXPECT_TRUE(grid.Occluded(o, up, 0.0, 10.0));
  EXPECT_FALSE(grid.Occluded(o, up, 0.0, 0.95)) << "the ray ends before the cell";
  // The cell [0.1, 0.2]^3 lies wholly inside, [0.5, 0.6] x ... only partly.
  grid.DropInside({ 0.05, 0.58, 0.05, 0.25, 0.05, 0.25 });
  EXPECT_EQ(grid.GetNumberOfMarkedCells(), 1u);
  EXPECT_FALSE(grid.Occluded(o, up, 0.0, 10.0));
  const double o2[3] = { 0.55, 0.15, -1.0 };
  EXPECT_TRUE(grid.Occluded(o2, up, 0.0, 10.0));
}
