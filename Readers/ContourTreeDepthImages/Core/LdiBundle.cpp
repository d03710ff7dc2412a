// SPDX-License-Identifier: BSD-3-Clause
#include "LdiBundle.h"

#include <charconv>
#include <cmath>

namespace raysuite::ldi
{
namespace
{
/// Shortest text that reads back as the same double.
std::string Text(double value)
{
  char text[64];
  const auto result = std::to_chars(text, text + sizeof(text), value);
  return std::string(text, result.ptr);
}

void Normalize(double v[3])
{
  const double length = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  for (int i = 0; i < 3; ++i)
  {
    v[i] = length > 0.0 ? v[i] / length : 0.0;
  }
}

void Cross(const double a[3], const double b[3], double out[3])
{
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

bool AllFinite(const double* v, int n)
{
  for (int i = 0; i < n; ++i)
  {
    if (!std::isfinite(v[i]))
    {
      return false;
    }
  }
  return true;
}

std::string SizeMismatch(const char* name, std::size_t size, std::uint64_t expected)
{
  return std::string(name) + " holds " + std::to_string(size) + " values but the counts sum to " +
    std::to_string(expected) + " fragments";
}
} // namespace

std::vector<std::uint64_t> ComputeOffsets(const std::vector<std::uint32_t>& counts)
{
  std::vector<std::uint64_t> offsets(counts.size() + 1);
  offsets[0] = 0;
  for (std::size_t i = 0; i < counts.size(); ++i)
  {
    offsets[i + 1] = offsets[i] + counts[i];
  }
  return offsets;
}

std::uint32_t MaxLayers(const View& view)
{
  std::uint32_t layers = 0;
  for (const std::uint32_t c : view.Counts)
  {
    layers = std::max(layers, c);
  }
  return layers;
}

CameraFrame ComputeCameraFrame(const Camera& camera)
{
  CameraFrame frame;
  double forward[3];
  ViewAxes(camera.Position, camera.FocalPoint, camera.ViewUp, forward, frame.Right, frame.Up);
  for (int i = 0; i < 3; ++i)
  {
    frame.Back[i] = -forward[i];
  }
  return frame;
}

void WorldToCameraNormal(const CameraFrame& frame, const float world[3], float camera[3])
{
  const double* axes[3] = { frame.Right, frame.Up, frame.Back };
  for (int a = 0; a < 3; ++a)
  {
    camera[a] = float(axes[a][0] * world[0] + axes[a][1] * world[1] + axes[a][2] * world[2]);
  }
}

void CameraToWorldNormal(const CameraFrame& frame, const float camera[3], float world[3])
{
  for (int i = 0; i < 3; ++i)
  {
    world[i] =
      float(frame.Right[i] * camera[0] + frame.Up[i] * camera[1] + frame.Back[i] * camera[2]);
  }
}

std::string FindCameraProblem(const Camera& camera)
{
  if (!AllFinite(camera.Position, 3) || !AllFinite(camera.FocalPoint, 3) ||
    !AllFinite(camera.ViewUp, 3) || !std::isfinite(camera.ViewAngle) ||
    !std::isfinite(camera.ParallelScale) || !std::isfinite(camera.Near) ||
    !std::isfinite(camera.Far))
  {
    return "camera has a NaN or infinite parameter";
  }
  if (!(camera.Near < camera.Far))
  {
    return "camera near (" + Text(camera.Near) + ") is not below far (" + Text(camera.Far) + ")";
  }
  // Perspective depths are distances from the eye, and the range starts in
  // front of it: near 0 is a singular projection (the writer stores a small
  // positive near for a camera inside the volume).
  if (!camera.Parallel && !(camera.Near > 0.0))
  {
    return "camera attribute 'near' (" + Text(camera.Near) +
      ") is not positive on a perspective view (depths are distances from the eye, "
      "and the range must start in front of it)";
  }
  if (camera.Width <= 0 || camera.Height <= 0)
  {
    return "image size " + std::to_string(camera.Width) + " x " + std::to_string(camera.Height) +
      " is not positive";
  }
  double forward[3], side[3];
  for (int i = 0; i < 3; ++i)
  {
    forward[i] = camera.FocalPoint[i] - camera.Position[i];
  }
  Normalize(forward);
  double up[3] = { camera.ViewUp[0], camera.ViewUp[1], camera.ViewUp[2] };
  Normalize(up);
  Cross(forward, up, side);
  if (forward[0] == 0.0 && forward[1] == 0.0 && forward[2] == 0.0)
  {
    return "camera position equals its focal point";
  }
  if (side[0] * side[0] + side[1] * side[1] + side[2] * side[2] < 1e-12)
  {
    return "camera view up is zero or parallel to the view direction";
  }
  if (camera.Parallel ? !(camera.ParallelScale > 0.0)
                      : !(camera.ViewAngle > 0.0 && camera.ViewAngle < 180.0))
  {
    return camera.Parallel ? "parallel scale is not positive"
                           : "view angle is not in (0, 180) degrees";
  }
  return {};
}

std::string FindBranchProblem(const std::vector<Branch>& branches)
{
  for (std::size_t i = 0; i < branches.size(); ++i)
  {
    const std::int64_t parent = branches[i].Parent;
    if (parent < -1 || parent >= std::int64_t(i))
    {
      return "branch " + std::to_string(i) + " has parent " + std::to_string(parent) +
        ", out of range [-1, " + std::to_string(i) +
        ") (branches are in depth-first order, parents first)";
    }
  }
  return {};
}

std::string FindViewProblem(const View& view, std::size_t branchCount)
{
  const Camera& camera = view.Cam;
  std::string problem = FindCameraProblem(camera);
  if (!problem.empty())
  {
    return problem;
  }
  const std::uint64_t pixels = std::uint64_t(camera.Width) * std::uint64_t(camera.Height);
  if (view.Counts.size() != pixels)
  {
    return "counts hold " + std::to_string(view.Counts.size()) +
      " pixels, not width x height = " + std::to_string(pixels);
  }
  std::uint64_t fragments = 0;
  for (const std::uint32_t c : view.Counts)
  {
    fragments += c;
  }
  if (view.Depth.size() != fragments)
  {
    return SizeMismatch("depth", view.Depth.size(), fragments);
  }
  if (view.BranchIds.size() != fragments)
  {
    return SizeMismatch("branch_ids", view.BranchIds.size(), fragments);
  }
  if (view.Normals.size() != fragments)
  {
    return SizeMismatch("normals", view.Normals.size(), fragments);
  }
  if (!view.Scalars.empty() && view.Scalars.size() != fragments)
  {
    return SizeMismatch("scalars", view.Scalars.size(), fragments);
  }
  for (std::size_t f = 0; f < view.BranchIds.size(); ++f)
  {
    if (view.BranchIds[f] >= branchCount)
    {
      return "fragment " + std::to_string(f) + " has branch id " +
        std::to_string(view.BranchIds[f]) + ", not below the " + std::to_string(branchCount) +
        " branches";
    }
  }
  std::size_t f = 0;
  for (std::size_t pixel = 0; pixel < view.Counts.size(); ++pixel)
  {
    const std::size_t end = f + view.Counts[pixel];
    for (; f < end; ++f)
    {
      if (!std::isfinite(view.Depth[f]))
      {
        return "fragment " + std::to_string(f) + " has a NaN or infinite depth";
      }
      if (f + 1 < end && view.Depth[f + 1] < view.Depth[f])
      {
        return "pixel " + std::to_string(pixel) + " (x " + std::to_string(pixel % camera.Width) +
          ", y " + std::to_string(pixel / camera.Width) +
          ") has fragments out of front-to-back depth order";
      }
    }
  }
  return {};
}

} // namespace raysuite::ldi
