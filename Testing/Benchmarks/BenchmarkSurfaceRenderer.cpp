// SPDX-License-Identifier: BSD-3-Clause
// The Fluid Surface ray caster alone (no ParaView around it): one 480x270
// frame of a jittered fluid block, with offset culling (the thesis' scheme)
// and without it (the peer: full traversal of every ray), and with
// 16 ambient-occlusion rays per hit.
#include "FluidBlock.h"
#include "FluidSurfaceRayCaster.h"
#include "SurfaceImageRenderer.h"

#include <benchmark/benchmark.h>

namespace
{
// Looking down -z at the block's top (x, y in [-0.1, 0.9] -> NDC [-1, 1]).
constexpr double TopView[16] = { 2, 0, 0, -0.8, 0, 2, 0, -0.8, 0, 0, -0.1, 0, 0, 0, 0, 1 };

void RenderFrame(benchmark::State& state, bool culling, int ao)
{
  const int side = int(state.range(0));
  const raysuite::fluid::SurfaceKernels kernels = raysuite::fluid::testing::FluidBlock(side);
  raysuite::fluid::SurfaceSettings settings;
  settings.OffsetCulling = culling;
  raysuite::fluid::FluidSurfaceRayCaster caster;
  caster.Build(kernels, settings);
  raysuite::fluid::SurfaceShading shading;
  shading.AmbientOcclusionSamples = ao;
  shading.AmbientOcclusionDistance = 2.0 * kernels.AverageH;
  std::uint64_t rays = 0;
  for (auto _ : state)
  {
    const raysuite::fluid::SurfaceImage image =
      raysuite::fluid::SurfaceImageRenderer::Render(caster, TopView, 480, 270, shading);
    rays += image.Counters.PrimaryRays;
    benchmark::DoNotOptimize(image.RGBA.data());
  }
  state.counters["particles"] = double(side) * side * side;
  state.counters["rays/s"] = benchmark::Counter(double(rays), benchmark::Counter::kIsRate);
}

void BM_SurfaceFrame(benchmark::State& state)
{
  RenderFrame(state, true, 0);
}
void BM_SurfaceFrameNoCulling(benchmark::State& state)
{
  RenderFrame(state, false, 0);
}
void BM_SurfaceFrameAO16(benchmark::State& state)
{
  RenderFrame(state, true, 16);
}
} // namespace

BENCHMARK(BM_SurfaceFrame)->Arg(24)->Arg(48)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SurfaceFrameNoCulling)->Arg(24)->Arg(48)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SurfaceFrameAO16)->Arg(24)->Unit(benchmark::kMillisecond)->UseRealTime();
