// SPDX-License-Identifier: BSD-3-Clause
// Synthetic LDI bundles for the format tests and the example writer:
// random but valid branch decompositions and layered depth images, and a
// scratch directory per test.
#pragma once

#include "LdiBundle.h"
#include "NormalEncoding.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <unistd.h>
#include <utility>
#include <vector>

namespace raysuite::ldi::testing
{

/// A fresh directory, removed with everything in it at the end of scope.
class ScratchDirectory
{
public:
  explicit ScratchDirectory(const std::string& name)
    : Path(std::filesystem::temp_directory_path() /
        ("raysuite-ldi-" + name + "-" + std::to_string(::getpid())))
  {
    std::filesystem::remove_all(this->Path);
    std::filesystem::create_directories(this->Path);
  }
  ~ScratchDirectory()
  {
    std::error_code ignored;
    std::filesystem::remove_all(this->Path, ignored);
  }
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;

  std::string File(const std::string& name) const { return (this->Path / name).string(); }
  const std::filesystem::path Path;
};

inline Camera MakeCamera(std::int32_t width, std::int32_t height, bool parallel = false)
{
  Camera camera{};
  const double position[3] = { 3.0, -4.0, 2.5 };
  const double up[3] = { 0.0, 0.0, 1.0 };
  for (int i = 0; i < 3; ++i)
  {
    camera.Position[i] = position[i];
    camera.FocalPoint[i] = 0.0;
    camera.ViewUp[i] = up[i];
  }
  camera.ViewAngle = 30.0;
  camera.Parallel = parallel;
  camera.ParallelScale = 1.5;
  camera.Near = 3.25;
  camera.Far = 8.5;
  camera.Width = width;
  camera.Height = height;
  return camera;
}

/// A depth-first branch decomposition of n branches: each parent is a
/// random earlier branch, the root's saddle is -1.
inline std::vector<Branch> MakeBranches(std::size_t n, std::uint32_t seed = 1)
{
  std::mt19937 rng(seed);
  std::vector<Branch> branches(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    Branch& b = branches[i];
    b.Id = std::int64_t(1000 + 3 * i);
    b.Parent = i == 0 ? -1 : std::int64_t(rng() % i);
    b.Depth = i == 0 ? 0 : branches[std::size_t(b.Parent)].Depth + 1;
    b.SaddleVertex = i == 0 ? -1 : std::int64_t(rng() % 100000);
    b.ExtremumVertex = std::int64_t(rng() % 100000);
    b.SaddleValue = std::ldexp(double(rng()), -32);
    b.ExtremumValue = b.SaddleValue + std::ldexp(double(rng()), -30);
    b.Persistence = b.ExtremumValue - b.SaddleValue;
    b.Volume = std::int64_t(1 + rng() % 5000);
  }
  return branches;
}

/// A random layered depth image: 0..maxLayers fragments per pixel, depths
/// sorted in [Near, Far], ids below branchCount, unit normals.
inline View MakeView(const Camera& camera, std::size_t branchCount, std::uint32_t maxLayers,
  std::uint32_t seed, bool scalars)
{
  std::mt19937 rng(seed);
  View view;
  view.Cam = camera;
  view.Counts.resize(std::size_t(camera.Width) * std::size_t(camera.Height));
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::normal_distribution<float> gauss;
  for (std::uint32_t& count : view.Counts)
  {
    count = branchCount == 0 ? 0 : std::uint32_t(rng() % (maxLayers + 1));
    std::vector<float> depths(count);
    for (float& d : depths)
    {
      d = float(camera.Near + (camera.Far - camera.Near) * unit(rng));
    }
    std::sort(depths.begin(), depths.end());
    for (const float d : depths)
    {
      view.Depth.push_back(d);
      view.BranchIds.push_back(std::uint32_t(rng() % branchCount));
      const float n[3] = { gauss(rng), gauss(rng), gauss(rng) };
      view.Normals.push_back(EncodeNormal(n));
      if (scalars)
      {
        view.Scalars.push_back(gauss(rng));
      }
    }
  }
  return view;
}

/// A 1x1 view whose pixel holds the given fragments (front to back).
inline View MakePixelView(std::vector<float> depth, std::vector<std::uint32_t> ids,
  std::vector<std::uint16_t> normals, std::vector<float> scalars = {})
{
  View view;
  view.Cam = MakeCamera(1, 1);
  view.Counts = { std::uint32_t(depth.size()) };
  view.Depth = std::move(depth);
  view.BranchIds = std::move(ids);
  view.Normals = std::move(normals);
  view.Scalars = std::move(scalars);
  return view;
}

/// A layered depth image of nested, slightly bumpy spheres seen along the
/// view direction (branch i: sphere i, radius shrinking with i), so that
/// neighbouring pixels see the same surfaces as real renders do: each ray
/// enters the spheres it hits front to back and leaves them back to front.
/// `holes`: every how many pixels one is left empty (0: none).
inline View MakeSpheresView(
  const Camera& camera, std::size_t spheres, bool scalars, std::uint32_t holes = 0)
{
  View view;
  view.Cam = camera;
  const double middle = 0.5 * (camera.Near + camera.Far), half = 0.45 * (camera.Far - camera.Near);
  struct Hit
  {
    float Depth;
    std::uint32_t Id;
    float Normal[3];
  };
  std::vector<Hit> hits;
  std::uint64_t pixel = 0;
  for (std::int32_t y = 0; y < camera.Height; ++y)
  {
    for (std::int32_t x = 0; x < camera.Width; ++x, ++pixel)
    {
      const double u = 2.0 * (x + 0.5) / camera.Width - 1.0,
                   v = 2.0 * (y + 0.5) / camera.Height - 1.0;
      hits.clear();
      for (std::size_t i = 0; i < spheres && !(holes && pixel % holes == 0); ++i)
      {
        const double r =
          (1.0 - 0.8 * double(i) / double(spheres)) * (1.0 + 0.04 * std::sin(7.0 * u + 3.0 * v));
        const double h2 = r * r - u * u - v * v;
        if (h2 <= 0.0)
        {
          break;
        }
        const double h = std::sqrt(h2);
        for (const double side : { -1.0, 1.0 })
        {
          Hit hit{ float(middle + side * half * h), std::uint32_t(i),
            { float(u / r), float(v / r), float(-side * h / r) } };
          hits.push_back(hit);
        }
      }
      std::sort(
        hits.begin(), hits.end(), [](const Hit& a, const Hit& b) { return a.Depth < b.Depth; });
      view.Counts.push_back(std::uint32_t(hits.size()));
      for (const Hit& hit : hits)
      {
        view.Depth.push_back(hit.Depth);
        view.BranchIds.push_back(hit.Id);
        view.Normals.push_back(EncodeNormal(hit.Normal));
        if (scalars)
        {
          view.Scalars.push_back(hit.Depth * 0.5f + float(hit.Id));
        }
      }
    }
  }
  return view;
}

/// A time step with the given image sizes (one view each).
inline TimeStep MakeTimeStep(double time, std::size_t branchCount,
  const std::vector<std::pair<int, int>>& sizes, std::uint32_t seed)
{
  TimeStep step;
  step.Time = time;
  step.Branches = MakeBranches(branchCount, seed);
  for (std::size_t v = 0; v < sizes.size(); ++v)
  {
    Camera camera = MakeCamera(sizes[v].first, sizes[v].second, v % 2 == 1);
    camera.Position[0] += double(v);
    step.Views.push_back(
      MakeView(camera, branchCount, 4, seed * 131u + std::uint32_t(v), v % 2 == 0));
  }
  return step;
}

} // namespace raysuite::ldi::testing
