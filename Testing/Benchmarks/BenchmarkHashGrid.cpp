// SPDX-License-Identifier: BSD-3-Clause
// Hash grid and neighbourhood analysis on a jittered lattice fluid block:
// build, counts within h (the filter's hot loop), nearest distances, and a
// brute-force count as the peer the grid must beat.
#include "HashGrid.h"
#include "ParticleNeighborhoods.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace
{
constexpr double Spacing = 0.01;

std::vector<double> Fluid(std::size_t n)
{
  const int side = int(std::ceil(std::cbrt(double(n))));
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> jitter(-0.25 * Spacing, 0.25 * Spacing);
  std::vector<double> xyz;
  xyz.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i)
  {
    const std::size_t x = i % side, y = (i / side) % side, z = i / (std::size_t(side) * side);
    xyz.insert(xyz.end(),
      { x * Spacing + jitter(rng), y * Spacing + jitter(rng), z * Spacing + jitter(rng) });
  }
  return xyz;
}

void BM_Build(benchmark::State& state)
{
  const auto xyz = Fluid(std::size_t(state.range(0)));
  raysuite::fluid::HashGrid<double> grid;
  for (auto _ : state)
  {
    grid.Build(xyz.data(), xyz.size() / 3, Spacing / 0.4);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

// A fluid block and its grid, built outside the timed loop.
struct Prepared
{
  explicit Prepared(std::size_t count)
    : XYZ(Fluid(count))
    , N(XYZ.size() / 3)
  {
    this->Grid.Build(this->XYZ.data(), this->N, Spacing / 0.4);
  }
  std::vector<double> XYZ;
  std::size_t N;
  raysuite::fluid::HashGrid<double> Grid;
};

void BM_CountNeighbors(benchmark::State& state)
{
  const Prepared p(std::size_t(state.range(0)));
  const std::vector<double> h(p.N, Spacing / 0.4);
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(
      raysuite::fluid::ParticleNeighborhoods::CountNeighbors(p.Grid, p.N, h.data()));
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_NearestNeighborDistances(benchmark::State& state)
{
  const Prepared p(std::size_t(state.range(0)));
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(raysuite::fluid::ParticleNeighborhoods::NearestNeighborDistances(
      p.Grid, p.N, std::numeric_limits<double>::infinity()));
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_BruteForceCount(benchmark::State& state)
{
  const auto xyz = Fluid(std::size_t(state.range(0)));
  const std::size_t n = xyz.size() / 3;
  const double r2 = (Spacing / 0.4) * (Spacing / 0.4);
  for (auto _ : state)
  {
    std::size_t total = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
      for (std::size_t j = 0; j < n; ++j)
      {
        const double dx = xyz[3 * i] - xyz[3 * j], dy = xyz[3 * i + 1] - xyz[3 * j + 1],
                     dz = xyz[3 * i + 2] - xyz[3 * j + 2];
        total += dx * dx + dy * dy + dz * dz <= r2;
      }
    }
    benchmark::DoNotOptimize(total);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
} // namespace

BENCHMARK(BM_Build)->RangeMultiplier(10)->Range(10000, 1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CountNeighbors)
  ->RangeMultiplier(10)
  ->Range(10000, 1000000)
  ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NearestNeighborDistances)
  ->RangeMultiplier(10)
  ->Range(10000, 1000000)
  ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BruteForceCount)->Arg(10000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
