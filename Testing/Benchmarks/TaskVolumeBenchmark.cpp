// SPDX-License-Identifier: BSD-3-Clause
// raysuite_task_volume_benchmark: one Task Volume frame of a raw float32
// volume, timed, with its counters and the sampling throughput per core;
// optionally the RMSE against the single-block reference at another sample
// distance. Prints one RAYSUITE_METRICS line (Testing/Tools/run_benchmarks.py).
#include "TaskVolumeRenderer.h"

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

using namespace raysuite::tv;

int main(int argc, char** argv)
{
  std::map<std::string, std::string> opt{ { "--width", "1920" }, { "--height", "1080" }, { "--block", "32" },
    { "--tile", "64" }, { "--step", "1" }, { "--reference-step", "0" }, { "--culling", "1" }, { "--empty", "1" },
    { "--priority", "1" }, { "--threads", "0" }, { "--termination", "0.99" } };
  std::int64_t n = 0;
  for (int i = 1; i + 1 < argc; i += 2)
    opt[argv[i]] = argv[i + 1];
  if (!opt.count("--raw") || !opt.count("--size"))
  {
    std::cerr << "usage: raysuite_task_volume_benchmark --raw FILE --size N [--width W --height H --block B "
                 "--tile T --step S --reference-step R --culling 0|1 --empty 0|1 --priority 0|1 --threads K "
                 "--termination A]\n";
    return 2;
  }
  n = std::stoll(opt["--size"]);
  std::vector<float> values(std::size_t(n * n * n));
  std::ifstream(opt["--raw"], std::ios::binary).read(reinterpret_cast<char*>(values.data()), std::streamsize(values.size() * 4));
  const int threads = std::stoi(opt["--threads"]);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
    threads > 0 ? std::size_t(threads) : std::size_t(tbb::this_task_arena::max_concurrency()));
  ScalarVolume volume;
  volume.Dims = { n, n, n };
  volume.Values = values.data();
  // A ramp over the jet's range [0, 1]: the background transparent.
  std::vector<std::array<float, 4>> table(256);
  for (int i = 0; i < 256; ++i)
  {
    const float s = float(i) / 255.f;
    table[std::size_t(i)] = { s, 0.4f + 0.4f * s, 1 - s, s < 0.1f ? 0.f : 0.08f * s };
  }
  const TransferFunction tf(table, 0.0, 1.0, 1.0);
  VolumeCamera camera;
  const double c = 0.5 * double(n - 1);
  camera.FocalPoint[0] = camera.FocalPoint[1] = camera.FocalPoint[2] = c;
  camera.Position[0] = c + 1.6 * double(n), camera.Position[1] = c - 1.9 * double(n), camera.Position[2] = c + 0.9 * double(n);
  camera.ViewUp[0] = 0, camera.ViewUp[1] = 0, camera.ViewUp[2] = 1;
  camera.ViewAngle = 30;
  camera.Width = std::stoi(opt["--width"]);
  camera.Height = std::stoi(opt["--height"]);
  TaskVolumeOptions o;
  o.TileSize = std::stoi(opt["--tile"]);
  o.SkipEmptyBlocks = opt["--empty"] == "1";
  o.OpacityCulling = opt["--culling"] == "1";
  o.PriorityScheduling = opt["--priority"] == "1";
  o.Ray.SampleDistance = std::stod(opt["--step"]);
  o.Ray.EarlyTermination = std::stof(opt["--termination"]);
  auto t0 = std::chrono::steady_clock::now();
  const VolumeBlocks blocks(volume, std::stoll(opt["--block"]));
  const double blockSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const TaskVolumeRenderer renderer(volume, blocks, tf);
  VolumeCounters counters;
  t0 = std::chrono::steady_clock::now();
  const VolumeImage image = renderer.Render(camera, o, &counters);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int cores = threads > 0 ? threads : tbb::this_task_arena::max_concurrency();
  std::printf("RAYSUITE_METRICS {\"seconds\": %.6f, \"blocks_seconds\": %.6f, \"samples\": %llu, "
              "\"msamples_per_second_per_core\": %.3f, \"blocks_visible\": %llu, \"blocks_empty\": %llu, "
              "\"render_tasks\": %llu, \"cancelled\": %llu, \"composites\": %llu, \"threads\": %d",
    seconds, blockSeconds, (unsigned long long)counters.Samples, double(counters.Samples) / seconds / cores / 1e6,
    (unsigned long long)counters.BlocksVisible, (unsigned long long)counters.BlocksSkippedEmpty,
    (unsigned long long)counters.RenderTasks, (unsigned long long)counters.RenderTasksCancelled,
    (unsigned long long)counters.CompositeSteps, cores);
  const double reference = std::stod(opt["--reference-step"]);
  if (reference > 0)
  {
    RayCastOptions r;
    r.SampleDistance = reference;
    const VolumeImage ref = TaskVolumeRenderer::Reference(volume, tf, camera, r);
    double se = 0;
    for (std::size_t i = 0; i < ref.Rgba.size(); ++i)
      se += double(image.Rgba[i] - ref.Rgba[i]) * double(image.Rgba[i] - ref.Rgba[i]);
    std::printf(", \"rmse_255\": %.6f", 255.0 * std::sqrt(se / double(ref.Rgba.size())));
  }
  std::printf("}\n");
  return 0;
}
