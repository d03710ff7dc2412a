// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "BoundaryKind.h"
#include "KernelScalingFit.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace raysuite
{

/// Constants of the preprocessing, thesis 3.4.2; radii are factors of h_i.
struct KernelSettings
{
  double ThickBoundaryRadius = 0.8;    ///< r_b
  double ComponentRadius = 0.45;       ///< r_cc
  double SmoothingRadius = 1.25;       ///< r_s = r_b + r_cc
  double Lambda = 0.9;                 ///< smoothing strength
  double LambdaFewNeighbors = 0.1;     ///< ... below FewNeighbors neighbours
  std::uint32_t FewNeighbors = 20;     ///< fewer neighbours within h: isolated
  std::size_t ScalingSamples = 2000;   ///< inner particles sampled for k_s(h)
  int ScalingBuckets = 20;
  int ScalingDegree = 4;
  double AnisotropyRatio = 4.0;        ///< k_r
  double MaxNormalizedVelocity = 50.0; ///< v_max
  double MaxDeformation = 0.3;         ///< d
  double IsolatedSize = 0.35;          ///< k_n
  double InnerSphereScale = 0.5;       ///< s
};

/// What the renderer does with a particle.
enum class KernelRole : std::uint8_t
{
  InnerSphere = 0, ///< inside the thick boundary: a sphere for fast traversal
  Kernel = 1,      ///< thick boundary: an anisotropic kernel
  Skipped = 2,     ///< non-finite position, h or velocity: left out
};

struct KernelInput
{
  std::size_t Count = 0;
  const double* XYZ = nullptr;      ///< 3 per particle
  const double* H = nullptr;        ///< smoothing length per particle
  const double* Velocity = nullptr; ///< 3 per particle, may be null (zero velocity)
  const BoundaryKind* Kinds = nullptr;
};

/// Per-particle results; matrices row-major. G maps r to kernel space
/// (support ||G r|| <= 1): G = R diag(1 / a) R^T with semi-axes a (Stretch,
/// descending) along the columns of R (Rotation as a unit quaternion w, x, y,
/// z: the convention of ParaView's anisotropic Point Gaussian and OpenVDB).
struct KernelOutput
{
  std::vector<KernelRole> Role;
  std::vector<std::int32_t> Component; ///< thick boundary component, -1 otherwise
  std::vector<double> Smoothed;        ///< 3 per particle (x for inner ones)
  std::vector<double> G;               ///< 9 per particle, 0 unless Kernel
  std::vector<double> Stretch;         ///< 3 per particle
  std::vector<double> Rotation;        ///< 4 per particle
  std::vector<double> Extent;          ///< AABB half size (eq. 3.11), 3 per particle
  std::vector<double> Density;         ///< rho_i (eq. 3.2)
  std::vector<double> Coefficient;     ///< det(G_i) / rho_i
  std::vector<double> InnerRadius;     ///< s h_i for inner spheres, else 0

  KernelScalingFit Scaling;
  std::size_t Inner = 0, Kernels = 0, IsolatedKernels = 0, Skipped = 0, Components = 0;
  double MaxSemiAxis = 0.0;
};

/// The preprocessing of thesis 3.4.2 from particles with h and boundary kind
/// to anisotropic kernels: thick boundary, connected components, Laplacian
/// smoothing, automatic kernel scaling, weighted PCA with the anisotropy
/// clamp, velocity stretching of isolated particles, AABBs and densities.
/// Queries use HashGrid; loops run on TBB.
///
/// Deviation, on purpose: eq. 3.10 reads G = R(e_x, v) S^-1 / h, whose norm
/// ||G r|| = ||S^-1 r|| / h ignores R, so the ellipsoid would stay along x.
/// The stretch is meant along v, hence G = R S^-1 R^T / h here.
class AnisotropicKernels
{
public:
  static KernelOutput Compute(const KernelInput& input, const KernelSettings& settings);
};

} // namespace raysuite
