// SPDX-License-Identifier: BSD-3-Clause
// The in-memory model of a layered depth image (LDI) bundle (thesis 4.6):
// per time step the (simplified) branch decomposition of the contour tree and
// any number of layered depth images rendered from it. VTK-free, so that
// simulation code can write bundles in situ. On disk: LdiBundleWriter /
// LdiBundleReader, layout in Documentation/LdiBundleFormat.md.
#pragma once

#include "PixelCamera.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace raysuite::ldi
{

/// One branch of the (simplified) branch decomposition. Branches are kept in
/// depth-first (pre-)order, so a parent always comes before its children;
/// fragments and Parent refer to branches by their position in that order.
struct Branch
{
  std::int64_t Id;     ///< stable id (e.g. in the unsimplified decomposition), not an index
  std::int64_t Parent; ///< position of the parent branch, -1 for the root
  std::int64_t SaddleVertex, ExtremumVertex; ///< grid vertex ids (-1 for root saddle)
  double SaddleValue, ExtremumValue;
  double Persistence;  ///< |extremum - saddle|
  std::int64_t Volume; ///< vertex count
  std::int32_t Depth;  ///< 0 for the root
};

/// The camera a view was rendered with (intrinsic + extrinsic, VTK's
/// conventions), kept so that a viewer can shade the stored normals and
/// place the fragments in the world again.
struct Camera
{
  double Position[3], FocalPoint[3], ViewUp[3];
  double ViewAngle;     ///< degrees, vertical (perspective)
  bool Parallel;        ///< parallel projection
  double ParallelScale; ///< half height in world units (parallel)
  double Near, Far;     ///< ray-distance range covered by the fragments
  std::int32_t Width, Height;
};

/// The ray casters' camera of a view (no window centre: a view is one
/// whole image), whose rays the fragments lie on.
inline PixelCamera PixelCameraOf(const Camera& camera)
{
  PixelCamera c;
  std::copy(camera.Position, camera.Position + 3, c.Position);
  std::copy(camera.FocalPoint, camera.FocalPoint + 3, c.FocalPoint);
  std::copy(camera.ViewUp, camera.ViewUp + 3, c.ViewUp);
  c.ViewAngle = camera.ViewAngle;
  c.Parallel = camera.Parallel;
  c.ParallelScale = camera.ParallelScale;
  c.Width = camera.Width;
  c.Height = camera.Height;
  return c;
}

/// One layered depth image in compressed-row layout: per pixel only the
/// fragment count (offsets are its prefix sum, see ComputeOffsets), and flat
/// per-fragment arrays, pixel after pixel.
struct View
{
  Camera Cam;
  /// Width*Height fragments per pixel, row-major, row 0 = bottom
  std::vector<std::uint32_t> Counts;
  /// per fragment, ray distance from the camera, front to back within a pixel
  std::vector<float> Depth;
  std::vector<std::uint32_t> BranchIds; ///< per fragment: position in TimeStep::Branches
  /// Per fragment, spheremap-encoded (see EncodeNormal) unit normal in
  /// camera coordinates (x right, y up, z towards the viewer; see
  /// WorldToCameraNormal): the encoding is most precise around +z, where
  /// surfaces face the camera.
  std::vector<std::uint16_t> Normals;
  std::vector<float> Scalars; ///< per fragment, optional (empty = not stored)
};

/// One simulation time step: its branch decomposition and the views
/// rendered from it.
struct TimeStep
{
  double Time;
  std::vector<Branch> Branches; ///< depth-first order
  std::vector<View> Views;
};

/// How the writer stores fragment depth: 16-bit fixed point over
/// [Near, Far] (float depth barely compresses), or the floats as they are.
enum class DepthStorage
{
  Quantized16,
  Float32
};

struct WriteOptions
{
  DepthStorage Depth = DepthStorage::Quantized16;
  int DeflateLevel = 6; ///< zlib level 0-9; 6 is the thesis' compromise of size and speed
  /// 2 (default): depth and normals predicted from the neighbouring pixels
  /// (about 30% smaller files); 1: as they are, for readers older than
  /// version 2. See Documentation/LdiBundleFormat.md.
  int FormatVersion = 2;
};

/// Fragments in a view (the length of its per-fragment arrays).
inline std::uint64_t FragmentCount(const View& view)
{
  return view.Depth.size();
}

/// Per-pixel start offsets into the fragment arrays: Width*Height+1 entries,
/// the last one is the fragment count.
std::vector<std::uint64_t> ComputeOffsets(const std::vector<std::uint32_t>& counts);

/// The largest number of fragments in one pixel.
std::uint32_t MaxLayers(const View& view);

/// 16-bit fixed point depth: q = round((d - Near) / (Far - Near) * 65535),
/// clamped to [0, 65535] (NaN gives 0); the round trip errs by at most half a step,
/// (Far - Near) / 131070.
inline std::uint16_t QuantizeDepth(float depth, double nearDist, double farDist)
{
  const double t = (double(depth) - nearDist) / (farDist - nearDist) * 65535.0;
  // !(t > 0) also catches NaN, which std::lround must not see.
  return !(t > 0.0) ? 0 : std::uint16_t(std::lround(std::min(t, 65535.0)));
}

inline float DequantizeDepth(std::uint16_t q, double nearDist, double farDist)
{
  return float(nearDist + (farDist - nearDist) * (double(q) / 65535.0));
}

/// The camera's orthonormal frame in world coordinates: Right, Up (ViewUp
/// made orthogonal to the view direction) and Back (from the focal point
/// towards the camera), the x, y, z axes of camera coordinates
/// (PixelCamera's ViewAxes; all zero for a degenerate camera).
struct CameraFrame
{
  double Right[3], Up[3], Back[3];
};
CameraFrame ComputeCameraFrame(const Camera& camera);

/// Normals between world and camera coordinates (rotation by the frame).
void WorldToCameraNormal(const CameraFrame& frame, const float world[3], float camera[3]);
void CameraToWorldNormal(const CameraFrame& frame, const float camera[3], float world[3]);

/// Consistency checks shared by the writer (which refuses to write such
/// data) and the reader (which refuses to return it). Each returns an empty
/// string when all is well, else what is wrong, in words a user can act on.
std::string FindCameraProblem(const Camera& camera);
/// Parent in [-1, position) (depth-first order, hence no cycles).
std::string FindBranchProblem(const std::vector<Branch>& branches);
/// Counts of Width*Height pixels summing to the length of every
/// per-fragment array, branch ids below branchCount, finite depths sorted
/// front to back within each pixel.
std::string FindViewProblem(const View& view, std::size_t branchCount);

} // namespace raysuite::ldi
