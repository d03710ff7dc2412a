// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "BoundaryKind.h"
#include "ComponentMerge.h"
#include "KernelScalingFit.h"
#include "ParticleNeighborhoods.h"
#include "RankReduction.h"
#include "RealInput.h"
#include "RealOutput.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace raysuite::fluid
{

/// Constants of the preprocessing, thesis 3.4.2; radii are factors of h_i.
struct KernelSettings
{
  double ThickBoundaryRadius = 0.8; ///< r_b
  double ComponentRadius = 0.45;    ///< r_cc
  double SmoothingRadius = 1.25;    ///< r_s = r_b + r_cc
  double Lambda = 0.9;              ///< smoothing strength
  double LambdaFewNeighbors = 0.1;  ///< ... below FewNeighbors neighbours
  /// Fewer neighbours within h: isolated (Particle Neighborhoods' threshold).
  std::uint32_t FewNeighbors = NeighborhoodSettings().IsolatedNeighborThreshold;
  std::size_t ScalingSamples = 2000; ///< inner particles sampled for k_s(h)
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
  static constexpr std::size_t AllOwned = ~std::size_t(0);

  std::size_t Count = 0;
  RealInput XYZ;             ///< 3 per particle
  const double* H = nullptr; ///< smoothing length per particle
  RealInput Velocity;        ///< 3 per particle, may be null (zero velocity)
  const BoundaryKind* Kinds = nullptr;

  /// Ghosted runs over ranks: particles [0, Owned) are this rank's own, the
  /// rest copies of other ranks' particles within GhostWidth of them; each
  /// rank computes its own particles' results (see AnisotropicKernels).
  /// AllOwned: not ghosted.
  std::size_t Owned = AllOwned;
  /// The neighbour grid's cell size and lower corner, the same on every
  /// rank (the average h and the lower corner of all particles), so that
  /// every rank visits neighbours in one rank's order; 0 / null: this
  /// input's own.
  double CellSize = 0.0;
  const double* GridOrigin = nullptr;
  /// Joins the components over the ranks (ghosted runs); null: this
  /// input's components are all there are.
  const ComponentMerge* Merge = nullptr;

  /// How far around its own particles a rank needs ghosts for its own
  /// results to equal one rank's: a density sums the kernels whose
  /// ellipsoid (maxSemiAxis) reaches its smoothed position, both ends moved
  /// by up to lambda r_s h by the smoothing; each such kernel's PCA needs
  /// its neighbours within h smoothed, from theirs within r_s h, whose
  /// thick-boundary marks come from r_b h further.
  static double GhostWidth(const KernelSettings& s, double hMax, double maxSemiAxis)
  {
    const double moved = 2.0 * s.Lambda * s.SmoothingRadius;
    return maxSemiAxis + (moved + 1.0 + s.SmoothingRadius + s.ThickBoundaryRadius) * hMax;
  }
};

/// Where the per-particle results go: caller-owned arrays, one row per
/// particle of the caller (null pointers are not written). Matrices are
/// row-major. G maps r to kernel space (support ||G r|| <= 1):
/// G = R diag(1 / a) R^T with semi-axes a (Stretch, descending) along the
/// columns of R (Rotation as a unit quaternion w, x, y, z: the convention of
/// ParaView's anisotropic Point Gaussian and OpenVDB).
struct KernelArrays
{
  /// Row of input particle i, or -1 when the caller does not want it (a
  /// particle held by another rank); null: row i.
  const std::int64_t* Row = nullptr;
  KernelRole* Role = nullptr;
  std::int32_t* Component = nullptr; ///< thick boundary component (in space order), -1 otherwise
  RealOutput Smoothed;               ///< 3 per row (x for inner ones)
  RealOutput G;                      ///< 9 per row, 0 unless Kernel
  RealOutput Stretch;                ///< 3 per row
  RealOutput Rotation;               ///< 4 per row
  RealOutput Extent;                 ///< AABB half size (eq. 3.11), 3 per row
  RealOutput Density;                ///< rho_i (eq. 3.2)
  RealOutput Coefficient;            ///< det(G_i) / rho_i
  RealOutput InnerRadius;            ///< s h_i for inner spheres, else 0
  /// The rank that smoothed, shaped and weighed a thick-boundary particle
  /// (the split of the work over ranks, thesis 3.5); -1 for the others.
  std::int32_t* PreprocessedBy = nullptr;

  /// Writes the values of a skipped particle (role Skipped, zeros, -1) into
  /// `row`; Compute does so for the skipped particles it is given.
  void Clear(std::size_t row) const;
};

/// What one run found, the same on every rank.
struct KernelSummary
{
  KernelScalingFit Scaling;
  std::size_t Inner = 0, Kernels = 0, IsolatedKernels = 0, Skipped = 0, Components = 0;
  double MaxSemiAxis = 0.0;
  /// Wall-clock seconds of each step on this rank, in order.
  std::vector<std::pair<std::string, double>> StepSeconds;
};

/// The results in vectors owned by the output, in the input's order.
struct KernelOutput : KernelSummary
{
  std::vector<KernelRole> Role;
  std::vector<std::int32_t> Component;
  std::vector<double> Smoothed, G, Stretch, Rotation, Extent, Density, Coefficient, InnerRadius;
  std::vector<std::int32_t> PreprocessedBy;
};

/// The preprocessing of thesis 3.4.2 from particles with h and boundary kind
/// to anisotropic kernels: thick boundary, connected components, Laplacian
/// smoothing, automatic kernel scaling, weighted PCA with the anisotropy
/// clamp, velocity stretching of isolated particles, AABBs and densities.
/// Queries use HashGrid over the particles renumbered in its cell order
/// (neighbours adjacent in memory), ties ordered by the particles' data, so
/// the result does not depend on the input order; loops run on TBB.
///
/// Ghosted (KernelInput::Owned): each rank holds its own particles and the
/// ghosts within KernelInput::GhostWidth of them, works on all of them and
/// keeps its own results; the ranks only sum counts, gather the scaling
/// samples, reduce the density classes and merge the components (through
/// KernelInput::Merge). With the common grid of KernelInput::CellSize and
/// GridOrigin every own particle sees the neighbours, in the order, one rank
/// holding all particles sees: its results are one rank's.
///
/// (Thesis 3.5 gives every rank the complete particle set and splits each
/// step over the ranks; that replicated the data on every rank and is not
/// done.)
///
/// Deviation, on purpose: eq. 3.10 reads G = R(e_x, v) S^-1 / h, whose norm
/// ||G r|| = ||S^-1 r|| / h ignores R, so the ellipsoid would stay along x.
/// The stretch is meant along v, hence G = R S^-1 R^T / h here.
class AnisotropicKernels
{
public:
  /// Results into vectors, in the input's order.
  static KernelOutput Compute(const KernelInput& input, const KernelSettings& settings,
    const RankReduction& ranks = RankReduction());

  /// Results straight into the caller's arrays (no copy of the output).
  static KernelSummary Compute(const KernelInput& input, const KernelSettings& settings,
    const KernelArrays& results, const RankReduction& ranks = RankReduction());
};

} // namespace raysuite::fluid
