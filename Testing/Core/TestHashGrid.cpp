// SPDX-License-Identifier: BSD-3-Clause
// HashGrid against brute force on the point sets that break grids: random,
// clustered, duplicated, empty, single, huge radii, far outliers.
#include "HashGrid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

namespace
{
using raysuite::fluid::HashGrid;

template <typename Real>
std::vector<std::uint32_t> BruteForce(const std::vector<Real>& xyz, const Real q[3], double radius)
{
  std::vector<std::uint32_t> hits;
  for (std::size_t i = 0; i < xyz.size() / 3; ++i)
  {
    const double dx = double(xyz[3 * i]) - double(q[0]);
    const double dy = double(xyz[3 * i + 1]) - double(q[1]);
    const double dz = double(xyz[3 * i + 2]) - double(q[2]);
    if (dx * dx + dy * dy + dz * dz <= radius * radius)
    {
      hits.push_back(std::uint32_t(i));
    }
  }
  return hits;
}

template <typename Real>
std::vector<std::uint32_t> GridQuery(const HashGrid<Real>& grid, const Real q[3], double radius)
{
  std::vector<std::uint32_t> hits;
  grid.ForEachInRadius(q, radius, [&](std::uint32_t i, double) { hits.push_back(i); });
  std::sort(hits.begin(), hits.end());
  return hits;
}

template <typename Real>
double BruteNearest(const std::vector<Real>& xyz, std::size_t self)
{
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < xyz.size() / 3; ++j)
  {
    if (j == self)
    {
      continue;
    }
    double d2 = 0;
    for (int a = 0; a < 3; ++a)
    {
      const double d = double(xyz[3 * j + a]) - double(xyz[3 * self + a]);
      d2 += d * d;
    }
    best = std::min(best, std::sqrt(d2));
  }
  return best;
}

// Queries at data points and at random places, several radii, also radii
// many cells wide; every answer must equal brute force exactly.
template <typename Real>
void ExpectMatchesBruteForce(
  const std::vector<Real>& xyz, double cell, const std::vector<double>& radii, unsigned seed = 7)
{
  HashGrid<Real> grid;
  grid.Build(xyz.data(), xyz.size() / 3, cell);
  ASSERT_EQ(grid.GetNumberOfPoints(), xyz.size() / 3);
  std::mt19937 rng(seed);
  const std::size_t n = xyz.size() / 3;
  std::vector<Real> queries;
  for (std::size_t i = 0; i < std::min<std::size_t>(n, 40); ++i)
  {
    const std::size_t k = n ? rng() % n : 0;
    queries.insert(queries.end(), { xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2] });
  }
  std::uniform_real_distribution<double> anywhere(-2.0, 3.0);
  for (int i = 0; i < 20; ++i)
  {
    queries.insert(
      queries.end(), { Real(anywhere(rng)), Real(anywhere(rng)), Real(anywhere(rng)) });
  }
  for (std::size_t q = 0; q < queries.size() / 3; ++q)
  {
    for (const double r : radii)
    {
      const auto expected = BruteForce(xyz, &queries[3 * q], r);
      EXPECT_EQ(GridQuery(grid, &queries[3 * q], r), expected)
        << "query " << q << " radius " << r << " cell " << cell;
      EXPECT_EQ(grid.CountInRadius(&queries[3 * q], r), expected.size());
    }
  }
  for (std::size_t i = 0; i < std::min<std::size_t>(n, 50); ++i)
  {
    EXPECT_DOUBLE_EQ(grid.NearestNeighborDistance(std::uint32_t(i)), BruteNearest(xyz, i));
  }
}

template <typename Real>
std::vector<Real> Uniform(std::size_t n, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Real> xyz(3 * n);
  for (auto& v : xyz)
  {
    v = Real(u(rng));
  }
  return xyz;
}

std::vector<double> Clustered(std::size_t n, unsigned seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 0.01);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> centres(3 * 5);
  for (auto& c : centres)
  {
    c = u(rng);
  }
  std::vector<double> xyz;
  for (std::size_t i = 0; i < n; ++i)
  {
    const std::size_t c = rng() % 5;
    for (int a = 0; a < 3; ++a)
    {
      xyz.push_back(centres[3 * c + a] + g(rng));
    }
  }
  return xyz;
}
} // namespace

TEST(HashGrid, RandomFloatMatchesBruteForce)
{
  ExpectMatchesBruteForce(Uniform<float>(2000, 1), 0.05, { 0.0, 0.01, 0.05, 0.12, 0.4 });
}

TEST(HashGrid, RandomDoubleMatchesBruteForce)
{
  ExpectMatchesBruteForce(Uniform<double>(2000, 2), 0.05, { 0.02, 0.05, 0.3 });
}

TEST(HashGrid, RadiusManyCellsWide)
{
  // Variable smoothing length: the cell is the mean h, some radii are 10x it.
  ExpectMatchesBruteForce(Uniform<double>(1500, 3), 0.01, { 0.1, 0.25 });
}

TEST(HashGrid, ClusteredSets)
{
  const auto xyz = Clustered(3000, 4);
  ExpectMatchesBruteForce(xyz, 0.02, { 0.005, 0.02, 0.08 });
  ExpectMatchesBruteForce(xyz, 0.001, { 0.005, 0.03 }); // many tiny cells
  ExpectMatchesBruteForce(xyz, 5.0, { 0.01, 0.1 });     // one huge cell
}

TEST(HashGrid, Duplicates)
{
  std::vector<double> xyz;
  for (int i = 0; i < 300; ++i)
  {
    xyz.insert(xyz.end(), { 0.5, 0.5, 0.5 });
  }
  const auto extra = Uniform<double>(100, 5);
  xyz.insert(xyz.end(), extra.begin(), extra.end());
  ExpectMatchesBruteForce(xyz, 0.1, { 0.0, 0.05, 0.3 });
  HashGrid<double> grid;
  grid.Build(xyz.data(), xyz.size() / 3, 0.1);
  EXPECT_EQ(grid.NearestNeighborDistance(0), 0.0);
  EXPECT_EQ(grid.GetNumberOfCells() <= 101u, true);
}

TEST(HashGrid, AllPointsIdentical)
{
  std::vector<float> xyz(3 * 50, 2.0f);
  ExpectMatchesBruteForce(xyz, 1.0, { 0.0, 1.0 });
}

TEST(HashGrid, Empty)
{
  HashGrid<double> grid;
  grid.Build(nullptr, 0, 0.1);
  const double q[3] = { 0, 0, 0 };
  EXPECT_EQ(grid.GetNumberOfPoints(), 0u);
  EXPECT_EQ(grid.CountInRadius(q, 1e30), 0u);
}

TEST(HashGrid, SingleParticle)
{
  const std::vector<double> xyz{ 1.0, -2.0, 3.0 };
  HashGrid<double> grid;
  grid.Build(xyz.data(), 1, 0.1);
  const double at[3] = { 1.0, -2.0, 3.0 }, far[3] = { 0, 0, 0 };
  EXPECT_EQ(grid.CountInRadius(at, 0.0), 1u);
  EXPECT_EQ(grid.CountInRadius(far, 1.0), 0u);
  EXPECT_EQ(grid.CountInRadius(far, 10.0), 1u);
  EXPECT_TRUE(std::isinf(grid.NearestNeighborDistance(0)));
}

TEST(HashGrid, RadiusLargerThanBoundingBox)
{
  const auto xyz = Uniform<double>(500, 6);
  HashGrid<double> grid;
  grid.Build(xyz.data(), 500, 0.01);
  const double centre[3] = { 0.5, 0.5, 0.5 }, outside[3] = { 40.0, -30.0, 7.0 };
  EXPECT_EQ(grid.CountInRadius(centre, 2.0), 500u);
  EXPECT_EQ(grid.CountInRadius(centre, 1e12), 500u);
  EXPECT_EQ(grid.CountInRadius(outside, 1e6), 500u);
  EXPECT_EQ(grid.CountInRadius(outside, 10.0), 0u);
}

TEST(HashGrid, FarOutliersWidenCellsButStayExact)
{
  // 2^20 cells per axis at most: a particle 1e9 cells away must not break keys.
  auto xyz = Uniform<double>(800, 8);
  xyz.insert(xyz.end(), { 1e7, -1e7, 5e6 });
  HashGrid<double> grid;
  grid.Build(xyz.data(), xyz.size() / 3, 0.01);
  EXPECT_GT(grid.GetCellSize(), 0.01);
  ExpectMatchesBruteForce(xyz, 0.01, { 0.05, 2.0, 3e7 });
  EXPECT_DOUBLE_EQ(grid.NearestNeighborDistance(800), BruteNearest(xyz, 800));
}

TEST(HashGrid, NegativeAndPlanarCoordinates)
{
  auto xyz = Uniform<double>(1000, 9);
  for (std::size_t i = 0; i < 1000; ++i)
  {
    xyz[3 * i] -= 10.0;   // negative
    xyz[3 * i + 2] = 0.0; // a plane: zero extent in z
  }
  ExpectMatchesBruteForce(xyz, 0.03, { 0.03, 0.1 });
}

TEST(HashGrid, RejectsBadInput)
{
  HashGrid<double> grid;
  const std::vector<double> ok{ 0, 0, 0, 1, 1, 1 };
  EXPECT_THROW(grid.Build(ok.data(), 2, 0.0), std::invalid_argument);
  EXPECT_THROW(grid.Build(ok.data(), 2, -1.0), std::invalid_argument);
  EXPECT_THROW(grid.Build(ok.data(), 2, std::nan("")), std::invalid_argument);
  const std::vector<double> bad{ 0, 0, 0, std::nan(""), 1, 1 };
  EXPECT_THROW(grid.Build(bad.data(), 2, 0.1), std::invalid_argument);
  const std::vector<double> inf{ 0, 0, 0, 1, std::numeric_limits<double>::infinity(), 1 };
  EXPECT_THROW(grid.Build(inf.data(), 2, 0.1), std::invalid_argument);
}

TEST(HashGrid, ConcurrentQueriesAgree)
{
  // Queries are const: running them from TBB threads gives the same counts.
  const auto xyz = Uniform<double>(5000, 10);
  HashGrid<double> grid;
  grid.Build(xyz.data(), 5000, 0.04);
  std::vector<std::size_t> serial(5000), parallel(5000);
  for (std::size_t i = 0; i < 5000; ++i)
  {
    serial[i] = grid.CountInRadius(&xyz[3 * i], 0.04);
  }
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
  {
    threads.emplace_back(
      [&, t]
      {
        for (std::size_t i = std::size_t(t); i < 5000; i += 4)
        {
          parallel[i] = grid.CountInRadius(&xyz[3 * i], 0.04);
        }
      });
  }
  for (auto& th : threads)
  {
    th.join();
  }
  EXPECT_EQ(serial, parallel);
}

// Queries keep the runs of their last box per thread; these are the ways a
// kept box could answer for the wrong points.
TEST(HashGrid, QueriesInSortedOrderShareBoxesAndStayExact)
{
  // Every point queried at radius = cell, in the grid's own order: the
  // densities' pattern, where most queries repeat the previous box.
  const auto xyz = Uniform<double>(2000, 11);
  HashGrid<double> grid;
  grid.Build(xyz.data(), 2000, 0.06);
  grid.AdoptSortedOrder([](std::uint32_t a, std::uint32_t b) { return a < b; });
  const double* sorted = grid.GetSortedPoints(); // point i at 3 i now
  const std::vector<double> inSortedOrder(sorted, sorted + xyz.size());
  for (std::size_t i = 0; i < 2000; ++i)
  {
    const double* q = &inSortedOrder[3 * i];
    ASSERT_EQ(GridQuery(grid, q, 0.06), BruteForce(inSortedOrder, q, 0.06)) << "point " << i;
  }
}

TEST(HashGrid, ARebuiltGridAnswersForItsNewPoints)
{
  // The same object, the same cells and the same query box, other points:
  // the box kept from before the rebuild must not be used.
  const auto a = Uniform<double>(500, 12), b = Uniform<double>(500, 13);
  const std::array<double, 3> origin{ 0.0, 0.0, 0.0 };
  const double q[3] = { 0.5, 0.5, 0.5 };
  HashGrid<double> grid;
  grid.Build(a.data(), 500, 0.1, origin);
  const auto before = GridQuery(grid, q, 0.1);
  ASSERT_EQ(before, BruteForce(a, q, 0.1));
  grid.Build(b.data(), 500, 0.1, origin);
  const auto after = GridQuery(grid, q, 0.1);
  EXPECT_EQ(after, BruteForce(b, q, 0.1));
  EXPECT_NE(after, before); // control: the two sets answer differently here
  EXPECT_EQ(grid.CountInRadius(q, 0.1), BruteForce(b, q, 0.1).size());
}

TEST(HashGrid, AlternatingGridsAndNestedQueriesStayExact)
{
  // Two grids with the same cells queried in turn, and a query made from
  // inside another query's visitor (the outer one's runs are in use).
  const auto a = Uniform<double>(800, 14), b = Uniform<double>(800, 15);
  const std::array<double, 3> origin{ 0.0, 0.0, 0.0 };
  HashGrid<double> ga, gb;
  ga.Build(a.data(), 800, 0.08, origin);
  gb.Build(b.data(), 800, 0.08, origin);
  for (std::size_t i = 0; i < 100; ++i)
  {
    const double* q = &a[3 * i];
    EXPECT_EQ(GridQuery(ga, q, 0.08), BruteForce(a, q, 0.08));
    EXPECT_EQ(GridQuery(gb, q, 0.08), BruteForce(b, q, 0.08));
  }
  const double q[3] = { 0.3, 0.6, 0.4 }, inner[3] = { 0.7, 0.2, 0.5 };
  std::vector<std::uint32_t> outer, nested;
  ga.ForEachInRadius(q, 0.08,
    [&](std::uint32_t i, double)
    {
      outer.push_back(i);
      if (outer.size() == 1)
      {
        nested = GridQuery(ga, inner, 0.08);
      }
    });
  std::sort(outer.begin(), outer.end());
  EXPECT_EQ(outer, BruteForce(a, q, 0.08));
  EXPECT_EQ(nested, BruteForce(a, inner, 0.08));
  ASSERT_FALSE(outer.empty());
  EXPECT_NE(nested, outer); // control: different places, different points
}
