// SPDX-License-Identifier: BSD-3-Clause
// raysuite_task_volume_benchmark: Task Volume frames of a raw float32
// volume, timed (the median of --frames after a first one), with its counters and the sampling
// throughput per core; optionally the RMSE against the single-block reference at another sample
// distance. Under mpiexec every rank holds a slab of the volume (--split:
// across x, y or z) and the frame is distributed. With --bricks FILE: the offline first image from
// a brick file (written from the raw volume when missing), next to the frame from memory and the
// pure read time of the bricks, the file's pages dropped from the page cache before each. Prints
// one RAYSUITE_METRICS line on rank 0 (Testing/Tools/run_benchmarks.py).
#include "BrickFile.h"
#include "TaskVolumeRenderer.h"

#include <fcntl.h>
#include <mpi.h>
#include <unistd.h>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

using namespace raysuite::tv;

namespace
{
/// Evicts a file's pages from the page cache, so the next read comes from disk.
void DropFromPageCache(const std::string& path)
{
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd >= 0)
  {
    ::fdatasync(fd);
    ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED);
    ::close(fd);
  }
}

double Since(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
} // namespace

int main(int argc, char** argv)
{
  MPI_Init(&argc, &argv);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  std::map<std::string, std::string> opt{ { "--width", "1920" }, { "--height", "1080" },
    { "--block", "32" }, { "--tile", "64" }, { "--step", "1" }, { "--reference-step", "0" },
    { "--culling", "1" }, { "--empty", "1" }, { "--priority", "1" }, { "--threads", "0" },
    { "--termination", "0.99" }, { "--bricks", "" }, { "--depth", "0" }, { "--trace", "" },
    { "--split", "2" }, { "--packets", "1" }, { "--helper", "1" }, { "--frames", "1" } };
  std::int64_t n = 0;
  // Options in pairs, each one known: a stray or misspelt one (say
  // "--split 0" as one argument) is an error, not a silent default.
  bool bad = false;
  for (int i = 1; i < argc; i += 2)
  {
    const std::string key = argv[i];
    if (i + 1 >= argc || (!opt.count(key) && key != "--raw" && key != "--size"))
    {
      if (rank == 0)
        std::cerr << "raysuite_task_volume_benchmark: unknown option or option without a value: '"
                  << key << "'\n";
      bad = true;
      break;
    }
    opt[key] = argv[i + 1];
  }
  if (!bad && std::stoi(opt["--frames"]) < 1)
  {
    if (rank == 0)
      std::cerr << "raysuite_task_volume_benchmark: --frames must be at least 1\n";
    bad = true;
  }
  if (bad || !opt.count("--raw") || !opt.count("--size"))
  {
    std::cerr << "usage: raysuite_task_volume_benchmark --raw FILE --size N [--width W --height H "
                 "--block B "
                 "--tile T --step S --reference-step R --culling 0|1 --empty 0|1 --priority 0|1 "
                 "--threads K "
                 "--termination A --depth Z --bricks FILE --packets 0|1 --split 0|1|2 --helper 0|1 "
                 "--frames N --trace FILE]\n";
    MPI_Finalize();
    return 2;
  }
  // N^2 x Z (Z = N by default: weak scaling stacks volumes along z); this
  // rank's slab of vertices [s0, s1] along --split (0, 1, 2: x, y, z),
  // sharing its border layers with the next.
  n = std::stoll(opt["--size"]);
  const std::int64_t depth = std::stoll(opt["--depth"]) > 0 ? std::stoll(opt["--depth"]) : n;
  const int split = std::stoi(opt["--split"]);
  const std::int64_t extent[3] = { n, n, depth };
  // The slab borders on block borders: a border through a block would leave
  // the next rank a sliver of it, one cell thick, whose tasks set up every
  // ray of the block's footprint for a sample or two (5% of a 2-rank frame).
  const std::int64_t block = std::stoll(opt["--block"]);
  auto border = [&](int r)
  {
    const std::int64_t even = (extent[split] - 1) * r / ranks;
    return std::min(extent[split] - 1, (even + block / 2) / block * block);
  };
  const std::int64_t s0 = border(rank), s1 = border(rank + 1);
  std::int64_t low[3] = { 0, 0, 0 }, dims[3] = { n, n, depth };
  low[split] = s0, dims[split] = s1 - s0 + 1;
  std::vector<float> values(std::size_t(dims[0] * dims[1] * dims[2]));
  {
    // The raw file holds N^3; deeper volumes repeat it along z.
    std::ifstream raw(opt["--raw"], std::ios::binary);
    std::vector<float> plane(std::size_t(n * n));
    for (std::int64_t z = low[2]; z < low[2] + dims[2]; ++z)
    {
      raw.seekg(std::streamoff((z % n) * n * n * 4));
      raw.read(reinterpret_cast<char*>(plane.data()), std::streamsize(n * n * 4));
      for (std::int64_t y = low[1]; y < low[1] + dims[1]; ++y)
        std::copy_n(&plane[std::size_t(low[0] + n * y)], dims[0],
          &values[std::size_t(dims[0] * ((y - low[1]) + dims[1] * (z - low[2])))]);
    }
  }
  const int threads = std::stoi(opt["--threads"]);
  const RankGroup group(MPI_COMM_WORLD);
  const int cores = threads > 0
    ? threads
    : (ranks > 1 ? group.DefaultThreads() : tbb::this_task_arena::max_concurrency());
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(cores));
  ScalarVolume volume;
  volume.Dims = { dims[0], dims[1], dims[2] };
  volume.Offset = { low[0], low[1], low[2] };
  volume.Values = values.data();
  // A ramp over the jet's range [0, 1]: the background transparent.
  std::vector<std::array<float, 4>> table(256);
  for (int i = 0; i < 256; ++i)
  {
    const float s = float(i) / 255.f;
    table[std::size_t(i)] = { s, 0.4f + 0.4f * s, 1 - s, s < 0.1f ? 0.f : 0.08f * s };
  }
  const TransferFunction tf(table, 0.0, 1.0, 1.0);
  raysuite::PixelCamera camera;
  const double c = 0.5 * double(n - 1), cz = 0.5 * double(depth - 1),
               far = double(std::max(n, depth));
  camera.FocalPoint[0] = camera.FocalPoint[1] = c;
  camera.FocalPoint[2] = cz;
  camera.Position[0] = c + 1.6 * far, camera.Position[1] = c - 1.9 * far,
  camera.Position[2] = cz + 0.9 * far;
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
  o.Ray.Packets = opt["--packets"] == "1";
  o.Threads = cores;
  o.IdleCoreHelper = opt["--helper"] == "1";
  o.TraceFile = opt["--trace"];
  auto t0 = std::chrono::steady_clock::now();
  const VolumeBlocks blocks(volume, block);
  const double blockSeconds = Since(t0);
  const TaskVolumeRenderer renderer(volume, blocks, tf, &group);
  VolumeCounters counters;
  // Two frames into one picture and one frame memory: the first pays for
  // their pages, the second is the frame time of an interactive session
  // (the representation keeps both between frames).
  auto timedFrame = [&](const TaskVolumeRenderer& r, VolumeImage& picture, VolumeCounters& work,
                      TaskVolumeRenderer::FrameMemory* memory)
  {
    MPI_Barrier(MPI_COMM_WORLD); // all ranks start together
    const auto start = std::chrono::steady_clock::now();
    r.Render(camera, o, picture, &work, memory);
    return Since(start);
  };
  VolumeImage image;
  TaskVolumeRenderer::FrameMemory memory;
  const double firstFrame = timedFrame(renderer, image, counters, &memory);
  // The median of several frames: one frame of these shared machines can
  // be a third off, and what drifts from frame to frame (memory kept in
  // the frame memory) shows only after the second.
  const int frames = std::stoi(opt["--frames"]);
  std::vector<double> times;
  for (int k = 0; k < frames; ++k)
    times.push_back(timedFrame(renderer, image, counters, &memory));
  std::nth_element(times.begin(), times.begin() + frames / 2, times.end());
  const double seconds = times[std::size_t(frames / 2)];
  std::string extra;
  if (!opt["--bricks"].empty())
  {
    // Offline: a brick file of the whole volume (one rank writes it).
    const std::string path = opt["--bricks"];
    if (rank == 0 && ::access(path.c_str(), R_OK) != 0)
    {
      std::vector<float> whole(std::size_t(n * n * depth));
      std::ifstream raw(opt["--raw"], std::ios::binary);
      for (std::int64_t z = 0; z < depth; ++z)
      {
        raw.seekg(std::streamoff((z % n) * n * n * 4));
        raw.read(reinterpret_cast<char*>(whole.data() + z * n * n), std::streamsize(n * n * 4));
      }
      ScalarVolume all = volume;
      all.Dims = { n, n, depth };
      all.Offset = { 0, 0, 0 };
      all.Values = whole.data();
      WriteBrickFile(path, all, block, "jet");
    }
    MPI_Barrier(MPI_COMM_WORLD);
    auto file = std::make_shared<const BrickFileReader>(path);
    // This rank's bricks: a slab of them along the split axis.
    std::vector<std::size_t> mine;
    const auto& info = file->Info();
    for (std::size_t b = 0; b < info.Bricks(); ++b)
    {
      const std::int64_t at[3] = { std::int64_t(b) % info.Count[0],
        (std::int64_t(b) / info.Count[0]) % info.Count[1],
        std::int64_t(b) / (info.Count[0] * info.Count[1]) };
      const std::int64_t owner =
        std::min<std::int64_t>(ranks - 1, at[split] * ranks / info.Count[split]);
      if (owner == rank)
        mine.push_back(b);
    }
    // The pure read time of the bricks the frame needs (non-empty ones).
    DropFromPageCache(path);
    MPI_Barrier(MPI_COMM_WORLD);
    t0 = std::chrono::steady_clock::now();
    std::vector<float> buffer(info.BrickValues());
    for (std::size_t b : mine)
      if (!tf.Transparent(info.Min[b], info.Max[b]))
        file->ReadBrick(b, buffer.data());
    double readSeconds = Since(t0);
    MPI_Allreduce(MPI_IN_PLACE, &readSeconds, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    DropFromPageCache(path);
    BrickCache cache(file, mine);
    const TaskVolumeRenderer offline(cache, tf, &group);
    VolumeCounters first;
    VolumeImage offlineImage;
    const double firstSeconds = timedFrame(offline, offlineImage, first, nullptr);
    char text[512];
    std::snprintf(text, sizeof text,
      ", \"first_image_seconds\": %.6f, \"read_seconds\": %.6f, \"in_memory_seconds\": %.6f, "
      "\"first_image_ratio\": %.4f, \"bricks_read\": %llu, \"bytes_read\": %llu",
      firstSeconds, readSeconds, firstFrame, firstSeconds / (firstFrame + readSeconds),
      (unsigned long long)first.BlocksLoaded, (unsigned long long)first.BytesRead);
    extra = text;
  }
  if (rank == 0)
    std::printf(
      "RAYSUITE_METRICS {\"seconds\": %.6f, \"blocks_seconds\": %.6f, \"samples\": %llu, "
      "\"msamples_per_second_per_core\": %.3f, \"blocks_visible\": %llu, \"blocks_empty\": %llu, "
      "\"render_tasks\": %llu, \"cancelled\": %llu, \"composites\": %llu, \"threads\": %d, "
      "\"ranks\": %d, \"bytes_sent\": %llu, \"helper_tasks\": %llu, \"first_frame_seconds\": "
      "%.6f%s",
      seconds, blockSeconds, (unsigned long long)counters.Samples,
      double(counters.Samples) / seconds / (cores * ranks) / 1e6,
      (unsigned long long)counters.BlocksVisible, (unsigned long long)counters.BlocksSkippedEmpty,
      (unsigned long long)counters.RenderTasks, (unsigned long long)counters.RenderTasksCancelled,
      (unsigned long long)counters.CompositeSteps, cores, ranks,
      (unsigned long long)counters.BytesSent, (unsigned long long)counters.HelperTasks, firstFrame,
      extra.c_str());
  const double reference = std::stod(opt["--reference-step"]);
  if (reference > 0 && rank == 0 && ranks == 1)
  {
    RayCastOptions r; // converged: fine steps, no early termination
    r.SampleDistance = reference;
    r.EarlyTermination = 1.0f;
    const VolumeImage ref = TaskVolumeRenderer::Reference(volume, tf, camera, r);
    double se = 0;
    for (std::size_t i = 0; i < ref.Rgba.size(); ++i)
      se += double(image.Rgba[i] - ref.Rgba[i]) * double(image.Rgba[i] - ref.Rgba[i]);
    std::printf(", \"rmse_255\": %.6f", 255.0 * std::sqrt(se / double(ref.Rgba.size())));
  }
  if (rank == 0)
    std::printf("}\n");
  MPI_Finalize();
  return 0;
}
