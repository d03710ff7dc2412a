// SPDX-License-Identifier: BSD-3-Clause
// raysuite_ctdi_benchmark: one ContourTreeDepthImages run on a raw volume,
// timed step by step, for the benchmark specs (Testing/Benchmarks/ctdi_*.json):
// contour tree and simplification, layered depth image rendering, bundle
// size raw and deflated, depth error against a finer reference render and
// of the 16-bit depth, and the explorer's load and compositing time.
// Prints one RAYSUITE_METRICS line (Testing/Tools/run_benchmarks.py).
#include "DepthImageScene.h"
#include "LayeredDepthCompositor.h"
#include "LdiBundleReader.h"
#include "LdiBundleWriter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

using namespace raysuite::ctdi;
namespace ldi = raysuite::ldi;

namespace
{
double Seconds(std::chrono::steady_clock::time_point since)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

template <typename T>
std::vector<T> ReadRaw(const std::string& path, std::size_t n)
{
  std::ifstream in(path, std::ios::binary);
  std::vector<T> v(n);
  in.read(reinterpret_cast<char*>(v.data()), std::streamsize(n * sizeof(T)));
  if (!in)
    throw std::runtime_error("cannot read " + std::to_string(n) + " values from " + path);
  return v;
}

/// A three-quarter view of the volume, the bounding sphere in view.
ldi::Camera ThreeQuarterView(
  const GridTopology& grid, const std::array<double, 3>& spacing, int w, int h)
{
  ldi::Camera c{};
  double center[3], r2 = 0;
  for (int a = 0; a < 3; ++a)
  {
    const double e = spacing[a] * double(grid.Dimensions()[a] - 1);
    center[a] = 0.5 * e;
    r2 += 0.25 * e * e;
  }
  const double dir[3] = { 0.62, -0.70, 0.35 }; // from the centre towards the camera, about unit
  c.ViewAngle = 30;
  const double distance = std::sqrt(r2) / std::sin(15 * M_PI / 180);
  for (int a = 0; a < 3; ++a)
  {
    c.FocalPoint[a] = center[a];
    c.Position[a] = center[a] + distance * dir[a];
  }
  c.ViewUp[2] = 1;
  c.Width = w;
  c.Height = h;
  return c;
}
} // namespace

int main(int argc, char** argv)
{
  std::map<std::string, std::string> opt{ { "--type", "float32" }, { "--max-branches", "256" },
    { "--width", "1920" }, { "--height", "1080" }, { "--step", "0.25" }, { "--depth", "q16" },
    { "--composite-frames", "0" }, { "--reference-step", "0" },
    { "--bundle", "/tmp/raysuite_ctdi_benchmark.ctdi" } };
  std::int64_t dims[3] = { 0, 0, 0 };
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--dims" && i + 3 < argc)
      for (auto& d : dims)
        d = std::stoll(argv[++i]);
    else if (i + 1 < argc)
      opt[a] = argv[++i];
  }
  if (!opt.count("--raw") || dims[0] < 2)
  {
    std::cerr << "usage: raysuite_ctdi_benchmark --raw FILE --dims X Y Z [--type float32|uint8] "
                 "[--max-branches K] [--width W] [--height H] [--step S] [--reference-step R] "
                 "[--depth q16|f32] [--composite-frames N] [--bundle OUT.ctdi]\n";
    return 2;
  }
  try
  {
    const GridTopology grid(dims[0], dims[1], dims[2]);
    const std::size_t n = std::size_t(grid.VertexCount());
    std::vector<float> values;
    if (opt["--type"] == "uint8")
    {
      const auto bytes = ReadRaw<std::uint8_t>(opt["--raw"], n);
      values.assign(bytes.begin(), bytes.end());
    }
    else
      values = ReadRaw<float>(opt["--raw"], n);
    const std::array<double, 3> origin{ 0, 0, 0 }, spacing{ 1, 1, 1 };

    SimplificationOptions so;
    so.MaximumBranches = std::stoul(opt["--max-branches"]);
    auto t0 = std::chrono::steady_clock::now();
    const ContourTreeSegmentation s = ContourTreeSegmentation::Compute(values.data(), grid, so);
    const double treeSeconds = Seconds(t0);

    t0 = std::chrono::steady_clock::now();
    const DepthImageScene scene(s, grid, values.data(), origin, spacing);
    const double sceneSeconds = Seconds(t0);
    const ldi::Camera camera =
      ThreeQuarterView(grid, spacing, std::stoi(opt["--width"]), std::stoi(opt["--height"]));
    RenderOptions ro;
    ro.SubCellStep = std::stod(opt["--step"]);
    RenderCounters counters;
    t0 = std::chrono::steady_clock::now();
    const ldi::View view = scene.Render(camera, ro, &counters);
    const double renderSeconds = Seconds(t0);

    std::printf(
      "RAYSUITE_METRICS {\"seconds\": %.6f, \"contour_tree_seconds\": %.6f, \"scene_seconds\": "
      "%.6f, "
      "\"render_seconds\": %.6f, \"branches\": %zu, \"kept_branches\": %zu, \"fragments\": %zu, "
      "\"samples\": %llu, \"homogeneous_cells\": %llu, \"cells\": %llu",
      renderSeconds, treeSeconds, sceneSeconds, renderSeconds, s.Decomposition.Branches.size(),
      scene.Branches().size(), view.Depth.size(), (unsigned long long)counters.Samples,
      (unsigned long long)counters.HomogeneousCells, (unsigned long long)counters.CellsVisited);

    // Depth error against a finer render: pixels whose branch sequences agree.
    const double reference = std::stod(opt["--reference-step"]);
    if (reference > 0)
    {
      RenderOptions fine = ro;
      fine.SubCellStep = reference;
      const ldi::View ref = scene.Render(camera, fine);
      const auto a = ldi::ComputeOffsets(view.Counts), b = ldi::ComputeOffsets(ref.Counts);
      double se = 0;
      std::size_t compared = 0, mismatched = 0, covered = 0;
      for (std::size_t p = 0; p < view.Counts.size(); ++p)
      {
        if (view.Counts[p] == 0 && ref.Counts[p] == 0)
          continue;
        ++covered;
        bool same = view.Counts[p] == ref.Counts[p];
        for (std::uint32_t k = 0; same && k < view.Counts[p]; ++k)
          same = view.BranchIds[a[p] + k] == ref.BranchIds[b[p] + k];
        if (!same)
        {
          ++mismatched;
          continue;
        }
        for (std::uint32_t k = 0; k < view.Counts[p]; ++k)
        {
          const double d = double(view.Depth[a[p] + k]) - double(ref.Depth[b[p] + k]);
          se += d * d;
          ++compared;
        }
      }
      std::printf(", \"depth_rmse_voxels\": %.6g, \"mismatched_pixels\": %.6g",
        compared ? std::sqrt(se / double(compared)) : 0.0,
        covered ? double(mismatched) / double(covered) : 0.0);
    }

    // Bundle: raw (file types, uncompressed) and stored (deflated) size.
    ldi::WriteOptions wo;
    wo.Depth =
      opt["--depth"] == "f32" ? ldi::DepthStorage::Float32 : ldi::DepthStorage::Quantized16;
    t0 = std::chrono::steady_clock::now();
    std::uint64_t packed = 0, stored = 0;
    {
      ldi::LdiBundleWriter writer(opt["--bundle"], wo);
      for (const auto& v : writer.AppendTimeStep({ 0.0, scene.Branches(), { view } }))
      {
        packed += v.PackedBytes;
        stored += v.StoredBytes;
      }
      writer.Close();
    }
    const double writeSeconds = Seconds(t0);
    std::ifstream file(opt["--bundle"], std::ios::binary | std::ios::ate);
    const double fileBytes = double(file.tellg());
    const double inputBytes = double(n * (opt["--type"] == "uint8" ? 1 : 4));
    std::printf(", \"write_seconds\": %.6f, \"raw_bytes\": %llu, \"deflated_bytes\": %llu, "
                "\"file_bytes\": %.0f, "
                "\"input_bytes\": %.0f, \"file_percent_of_input\": %.4f",
      writeSeconds, (unsigned long long)packed, (unsigned long long)stored, fileBytes, inputBytes,
      100.0 * fileBytes / inputBytes);

    // Read back: the stored depth's error, then the explorer's load and compositing.
    t0 = std::chrono::steady_clock::now();
    ldi::LdiBundleReader reader(opt["--bundle"]);
    const auto branches = reader.ReadBranches(0);
    const ldi::View back = reader.ReadView(0, 0);
    const double loadSeconds = Seconds(t0);
    double maxError = 0, se = 0;
    for (std::size_t f = 0; f < back.Depth.size(); ++f)
    {
      const double d = std::abs(double(back.Depth[f]) - double(view.Depth[f]));
      maxError = std::max(maxError, d);
      se += d * d;
    }
    std::printf(", \"load_seconds\": %.6f, \"stored_depth_max_error_voxels\": %.6g, "
                "\"stored_depth_rmse_voxels\": %.6g",
      loadSeconds, maxError, back.Depth.empty() ? 0.0 : std::sqrt(se / double(back.Depth.size())));
    const int frames = std::stoi(opt["--composite-frames"]);
    if (frames > 0)
    {
      const LayeredDepthCompositor compositor;
      const auto looks = LayeredDepthCompositor::ColorByValue(branches, BranchColorMap::HSV, 0.5f);
      std::vector<std::uint8_t> rgba;
      std::vector<double> times;
      for (int i = 0; i < frames; ++i)
      {
        t0 = std::chrono::steady_clock::now();
        compositor.Composite(back, looks, {}, rgba);
        times.push_back(Seconds(t0));
      }
      std::sort(times.begin(), times.end());
      std::printf(", \"composite_ms\": %.4f", 1000 * times[times.size() / 2]);
    }
    std::printf("}\n");
    if (!opt.count("--keep"))
      std::remove(opt["--bundle"].c_str());
  }
  catch (const std::exception& e)
  {
    std::cerr << "raysuite_ctdi_benchmark: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
