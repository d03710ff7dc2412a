// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "CandidateColumns.h"
#include "RayCounters.h"
#include "ScreenTileBins.h"
#include "SurfaceKernels.h"
#include "SurfaceSettings.h"

#include <embree3/rtcore.h>

#include <array>
#include <limits>
#include <vector>

namespace raysuite::fluid
{

struct SurfaceHit
{
  bool Hit = false;
  double T = std::numeric_limits<double>::infinity();
  std::array<double, 3> Normal{ 0.0, 0.0, 0.0 }; ///< outward (-grad phi), unit
  /// The kernels' attribute interpolated with their weights c_j P at the
  /// hit (when the kernels carry one).
  std::array<double, 3> Attribute{ 0.0, 0.0, 0.0 };
};

/// Direct ray casting of the iso-surface phi = threshold of anisotropic
/// kernels (thesis 3.4.3), with two Embree scenes of user geometry: the
/// kernels' ellipsoids and the inner spheres, both queried all-hit by
/// callbacks that gather intervals instead of reporting hits.
///
/// Embree works in float: the scene is shifted to a local origin (its
/// centre) and the callbacks intersect in double with the double ray kept
/// in the query context, so a scene 1e6 away from the origin renders as one
/// at the origin. Queries are const and thread safe.
class FluidSurfaceRayCaster
{
public:
  FluidSurfaceRayCaster();
  ~FluidSurfaceRayCaster();
  FluidSurfaceRayCaster(const FluidSurfaceRayCaster&) = delete;
  FluidSurfaceRayCaster& operator=(const FluidSurfaceRayCaster&) = delete;

  /// Builds both scenes. Non-finite kernels are ignored.
  void Build(const SurfaceKernels& kernels, const SurfaceSettings& settings = SurfaceSettings());
  /// Build() that frees the kernels once copied, before the BVHs are built
  /// (the peak memory of a first image).
  void Build(SurfaceKernels&& kernels, const SurfaceSettings& settings = SurfaceSettings());
  /// Every setting is read by the queries only: changing them needs no
  /// rebuild of the scenes (not while a query runs).
  void SetSettings(const SurfaceSettings& settings) { this->Settings = settings; }

  /// First crossing of the surface along origin + t dir with t in
  /// [tMin, tMax]; dir must be a unit vector, since the sampling step and
  /// the culling offset are lengths along the ray. Inside is phi >= threshold or inside an
  /// inner sphere. A ray that may start inside the fluid (camera inside,
  /// continuation rays) must say so: it skips offset culling, which assumes
  /// the first kernel entry is near the surface (thesis 3.4.3), and looks
  /// for the exit instead.
  SurfaceHit Trace(const double origin[3], const double dir[3], double tMin, double tMax,
    RayCounters& counters, bool startsOutside = true) const;

  /// The kernels pixel (X, Y) of an image may see, front to back
  /// (ScreenTileBins), for the first pass of its primary ray.
  struct FrontList
  {
    const ScreenTileBins::Entry* Begin = nullptr;
    const ScreenTileBins::Entry* End = nullptr;
    double Shift = 0.0; ///< ScreenTileBins::Shift() of the ray's origin
    int X = 0, Y = 0;
  };
  /// Trace() of a primary ray whose kernels come from `front` instead of
  /// the BVH (the inner spheres still from theirs).
  SurfaceHit Trace(const double origin[3], const double dir[3], double tMin, double tMax,
    RayCounters& counters, bool startsOutside, const FrontList& front) const;

  /// A primary ray that begins where it enters a rank's domain (sort-last
  /// rendering). Where it enters in empty space it is culled like a ray
  /// from the near plane. Where a kernel's support or an inner sphere
  /// straddles the face it may start inside the fluid: then it skips offset
  /// culling, and if it does start inside it reports nothing unless
  /// exitsVisible (the camera is in the fluid, so exits are what it sees):
  /// else a nearer domain holds the entry, and depth compositing would
  /// drop the exit anyway. front may be null (kernels from the BVH).
  SurfaceHit TraceFromDomainFace(const double origin[3], const double dir[3], double tMin,
    double tMax, RayCounters& counters, const FrontList* front, bool exitsVisible) const;

  /// Trace() for a ray that goes on behind a transparent layer: counted as
  /// a continuation ray, not as a primary ray.
  SurfaceHit Continue(const double origin[3], const double dir[3], double tMin, double tMax,
    RayCounters& counters, bool startsOutside) const;

  /// Whether anything of the fluid lies along origin + t dir, t in
  /// [tMin, tMax]: the cheap path of secondary rays (thesis 3.4.3): inner
  /// spheres first, any hit ends it; then the surface test without
  /// bisection, normals or attributes, and without offset culling (the ray
  /// starts among the kernels of the surface it leaves).
  bool Occluded(const double origin[3], const double dir[3], double tMin, double tMax,
    RayCounters& counters) const;

  std::size_t GetNumberOfKernels() const { return this->Kernels.size(); }
  /// World box of kernel i (as built: the ellipsoid is inside).
  void GetKernelBox(std::size_t i, double lo[3], double hi[3]) const
  {
    const KernelRecord& k = this->Kernels[i];
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = double(k.Center[a]) - double(k.Extent[a]) + this->Origin[a];
      hi[a] = double(k.Center[a]) + double(k.Extent[a]) + this->Origin[a];
    }
  }

  /// World centre and matrix G (row-major) of kernel i, as built.
  void GetKernel(std::size_t i, double center[3], double g[9]) const
  {
    const KernelRecord& k = this->Kernels[i];
    for (int a = 0; a < 3; ++a)
    {
      center[a] = double(k.Center[a]) + this->Origin[a];
    }
    for (int c = 0; c < 9; ++c)
    {
      g[c] = double(k.G[c]);
    }
  }

  /// phi at x over every kernel, without acceleration (references, tests).
  double FieldBruteForce(const double x[3]) const;
  /// Whether x lies inside the fluid (phi >= threshold or in an inner
  /// sphere), from the kernels and spheres that hold x (found by the BVHs).
  /// For the eye of a view, once per frame.
  bool Contains(const double x[3]) const;

  const SurfaceSettings& GetSettings() const { return this->Settings; }
  /// Whether the tile-list walks test four ellipsoids at a time in AVX2
  /// (where the CPU has it; the default) or one at a time: both find the
  /// same candidates to the bit. Process-wide, for tests and comparisons.
  static void SetVectorWalks(bool on);
  static bool GetVectorWalks();
  int GetAttributeComponents() const { return this->AttributeComponents; }
  /// The sampling step along rays in world units (SamplingStep h_avg).
  double GetStepLength() const { return this->Settings.SamplingStep * this->AverageH; }

  /// Public for the Embree callbacks.
  /// A kernel (or inner sphere) along the ray: where it is entered and left,
  /// and, for kernels, |G (x(t) - p)|^2 = R + S (t - C)^2 (C: the closest
  /// approach to the centre, R: the squared distance there, in kernel
  /// units) and the coefficient W, so that sampling phi costs a few
  /// multiplications per candidate instead of a matrix product on data far
  /// away in memory. Floats, computed in double: 28 bytes to gather and sort
  /// instead of 56 (the distances along one ray keep 7 digits, far finer
  /// than the sampling step).
  struct Interval
  {
    float T0, T1;
    float C = 0.0f, R = 0.0f, S = 0.0f, W = 0.0f;
    unsigned int Prim;
  };
  struct Query;

private:
  friend struct CallbackAccess;
  /// How a ray starts: at the near plane, or at a domain face where only
  /// entries count, or where entries and exits count.
  enum class FaceStart
  {
    None,
    EntriesOnly,
    EntriesAndExits
  };
  class RaySearch; // one TraceImpl's ray (FluidSurfaceRayCaster.cpp)
  SurfaceHit TraceImpl(const double origin[3], const double dir[3], double tMin, double tMax,
    RayCounters& counters, bool startsOutside, bool secondary, const FrontList* front = nullptr,
    FaceStart face = FaceStart::None) const;
  /// The candidate lists below are sorted by entry (T0).
  /// u = G (x - p) of a kernel (local coordinates); returns |u|.
  double KernelSpace(unsigned int prim, const double x[3], double u[3]) const;
  double FieldAt(const CandidateColumns& candidates, double t, RayCounters& counters) const;
  std::array<double, 3> Gradient(
    const double x[3], const std::vector<Interval>& candidates, double t) const;
  std::array<double, 3> InterpolateAttribute(
    const double x[3], const std::vector<Interval>& candidates, double t) const;

  void Release();
  void BuildFrom(
    const SurfaceKernels& kernels, const SurfaceSettings& settings, SurfaceKernels* release);
  // The phases of BuildFrom: Kernels, Attribute and the spheres copied
  // from k (those given by index, relative to Origin); Bounds of them;
  // the Embree device and scenes over them.
  void CopyKernels(const SurfaceKernels& k, const std::vector<std::size_t>& kernels,
    const std::vector<std::size_t>& spheres);
  void ComputeBounds();
  void BuildScenes(std::size_t kernelCount, std::size_t sphereCount);
  /// Whether the local ray o + t d, t in [tMin, tMax], meets the box of all
  /// kernels and spheres: most pixels of a view miss the fluid, and they
  /// must cost no more than this test.
  bool MeetsBounds(const double o[3], const double d[3], double tMin, double tMax) const;

  RTCDevice Device = nullptr;
  RTCScene KernelScene = nullptr;
  RTCScene SphereScene = nullptr;
  SurfaceSettings Settings;
  std::array<double, 3> Origin{ 0.0, 0.0, 0.0 }; ///< local origin of the scenes
  /// One kernel as the callbacks read it, in one cache line: centre
  /// (local), coefficient, G (row-major) and AABB half size, in float (the
  /// callbacks compute in double; local coordinates keep float's 7 digits
  /// relative to the scene, not to its distance from the world origin).
  struct alignas(64) KernelRecord
  {
    float Center[3];
    float W;
    float G[9];
    float Extent[3];
  };
  std::vector<KernelRecord> Kernels;
  std::vector<double> SphereCenter, SphereRadius, Attribute;
  int AttributeComponents = 0;
  double AverageH = 1.0;
  std::array<double, 6> Bounds{ 0.0, -1.0, 0.0, -1.0, 0.0, -1.0 }; ///< local; empty: lo > hi
};

} // namespace raysuite::fluid
