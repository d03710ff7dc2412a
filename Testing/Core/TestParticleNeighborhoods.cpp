// SPDX-License-Identifier: BSD-3-Clause
// Neighbourhood analysis on lattices, where counts and spacing are known.
#include "ParticleNeighborhoods.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

using raysuite::fluid::BoundaryKind;
using raysuite::fluid::HashGrid;
using raysuite::fluid::NeighborhoodSettings;
using raysuite::fluid::ParticleNeighborhoods;
using raysuite::fluid::RankReduction;

namespace
{
// A cube of n^3 particles with spacing s, plus optional far-away particles.
std::vector<double> Lattice(int n, double s)
{
  std::vector<double> xyz;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        xyz.insert(xyz.end(), { i * s, j * s, k * s });
  return xyz;
}

// Integer lattice points within radius r of the origin, the origin excluded.
std::uint32_t LatticeCount(double r)
{
  std::uint32_t c = 0;
  const int m = int(std::ceil(r));
  for (int k = -m; k <= m; ++k)
    for (int j = -m; j <= m; ++j)
      for (int i = -m; i <= m; ++i)
        c += (i * i + j * j + k * k <= r * r) && (i || j || k);
  return c;
}
} // namespace

TEST(ParticleNeighborhoods, LatticeCountsAndClasses)
{
  const double s = 0.05;
  auto xyz = Lattice(20, s);
  const std::size_t lattice = xyz.size() / 3;
  xyz.insert(xyz.end(), { 5.0, 5.0, 5.0 }); // an isolated droplet
  const std::size_t n = xyz.size() / 3;
  HashGrid<double> grid;
  grid.Build(xyz.data(), n, 2.5 * s);
  const std::vector<double> h(n, 2.5 * s);
  const auto counts = ParticleNeighborhoods::CountNeighbors(grid, n, h.data());
  const std::size_t centre = 10 + 20 * (10 + 20 * 10);
  EXPECT_EQ(counts[centre], LatticeCount(2.5));
  EXPECT_EQ(counts[lattice], 0u);

  const NeighborhoodSettings settings;
  const RankReduction single;
  const double reference = ParticleNeighborhoods::ReferenceNeighborCount(counts, settings, single);
  const auto kinds = ParticleNeighborhoods::Classify(counts, reference, settings);
  EXPECT_EQ(kinds[centre], BoundaryKind::Inner);
  EXPECT_EQ(kinds[lattice], BoundaryKind::Isolated);
  EXPECT_EQ(kinds[10 + 20 * 10], BoundaryKind::Boundary); // middle of a face
  EXPECT_NE(kinds[0], BoundaryKind::Inner);               // a corner
}

TEST(ParticleNeighborhoods, EstimatesSmoothingLengthFromSpacing)
{
  const double s = 0.02;
  const auto xyz = Lattice(24, s);
  const std::size_t n = xyz.size() / 3;
  const NeighborhoodSettings settings;
  const RankReduction single;
  HashGrid<double> grid;
  grid.Build(xyz.data(), n, ParticleNeighborhoods::CoarseCellSize(xyz.data(), n));
  EXPECT_NEAR(ParticleNeighborhoods::SampledSpacing(grid, n, 7), s, 1e-12);
  const double h0 = ParticleNeighborhoods::EstimateSmoothingLength(
    grid, n, std::numeric_limits<double>::infinity(), settings, single);
  EXPECT_NEAR(h0, s / 0.4, 1e-12);
  const std::vector<double> h(n, h0);
  const auto counts = ParticleNeighborhoods::CountNeighbors(grid, n, h.data());
  const double reference = ParticleNeighborhoods::ReferenceNeighborCount(counts, settings, single);
  // A cubic lattice has 80 neighbours within 2.5 s (shells at sqrt 5 and
  // sqrt 6 fall inside) instead of the continuous 65.4, which the density
  // correction turns into a 7% smaller h: exactly this, not more.
  EXPECT_EQ(reference, double(LatticeCount(2.5)));
  const double hd = ParticleNeighborhoods::SmoothingLengthFromDensity(h0, reference, settings);
  EXPECT_NEAR(hd / h0, std::cbrt(4.0 * M_PI / 3.0 / 81.0) * 2.5, 1e-12);
  // All isolated: nothing to correct with.
  EXPECT_EQ(ParticleNeighborhoods::SmoothingLengthFromDensity(h0, 0.0, settings), h0);
}

TEST(ParticleNeighborhoods, JitteredLatticeRecoversSpacing)
{
  // Jitter shortens nearest distances but keeps the volume per particle s^3:
  // the estimate must follow the spacing, not the nearest distance.
  const double s = 0.02;
  auto xyz = Lattice(26, s);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-0.3 * s, 0.3 * s);
  for (auto& v : xyz)
  {
    v += jitter(rng);
  }
  const std::size_t n = xyz.size() / 3;
  const NeighborhoodSettings settings;
  const RankReduction single;
  HashGrid<double> grid;
  grid.Build(xyz.data(), n, s / 0.4);
  const double h0 = ParticleNeighborhoods::EstimateSmoothingLength(
    grid, n, std::numeric_limits<double>::infinity(), settings, single);
  EXPECT_LT(h0, 0.9 * s / 0.4);
  const std::vector<double> h(n, h0);
  const auto counts = ParticleNeighborhoods::CountNeighbors(grid, n, h.data());
  const double hd = ParticleNeighborhoods::SmoothingLengthFromDensity(
    h0, ParticleNeighborhoods::ReferenceNeighborCount(counts, settings, single), settings);
  EXPECT_NEAR(hd, s / 0.4, 0.08 * s / 0.4);
}

TEST(ParticleNeighborhoods, FindsInvalidValues)
{
  const std::vector<double> xyz{ 0, 0, 0, 1, 2, 3, 4, std::nan(""), 0 };
  EXPECT_EQ(ParticleNeighborhoods::FindNonFiniteCoordinate(xyz.data(), 3), 2u);
  EXPECT_EQ(ParticleNeighborhoods::FindNonFiniteCoordinate(xyz.data(), 2),
    ParticleNeighborhoods::NoInvalid);
  const std::vector<double> h{ 0.1, 0.2, 0.0, -1.0 };
  EXPECT_EQ(ParticleNeighborhoods::FindInvalidSmoothingLength(h.data(), 4), 2u);
  EXPECT_EQ(ParticleNeighborhoods::FindInvalidSmoothingLength(h.data(), 2),
    ParticleNeighborhoods::NoInvalid);
}
