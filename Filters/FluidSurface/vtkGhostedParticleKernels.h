// SPDX-License-Identifier: BSD-3-Clause
#ifndef vtkGhostedParticleKernels_h
#define vtkGhostedParticleKernels_h

#include "Core/AnisotropicKernels.h"
#include "Core/SpatialPartition.h"

#include <cstdint>
#include <functional>
#include <vector>

class vtkMultiProcessController;

/// Anisotropic kernels of particles split over ranks, without gathering
/// them: the particles are first moved to the rank whose box of space
/// (raysuite::fluid::SpatialPartition) they lie in (a split already in space, such
/// as a simulation's slabs, stays where it is), then each rank receives as
/// ghosts the other ranks' particles within the width its own results need
/// (KernelInput::GhostWidth), runs the ghosted core, and sends each result
/// back to the rank and row its particle came from. Collective; not a
/// vtkObject.
class vtkGhostedParticleKernels
{
public:
  /// This rank's particles as the filter holds them (one row per input
  /// point, read in place); the valid ones are the rows Valid[0 .. Count).
  struct Particles
  {
    std::size_t Count = 0;
    const long long* Valid = nullptr;
    raysuite::fluid::RealInput XYZ;
    const double* H = nullptr;
    const raysuite::fluid::BoundaryKind* Kinds = nullptr;
    raysuite::fluid::RealInput Velocity; ///< may be null on every rank
    std::size_t OutputRows = 0;          ///< rows of the output (valid and skipped particles)
  };

  /// Makes the output arrays with OutputRows + extra rows (extra: rows for
  /// the particles other ranks lend this one to shape, sent back to them
  /// afterwards; the caller then trims the arrays to OutputRows).
  using Allocate = std::function<raysuite::fluid::KernelArrays(std::size_t extra)>;

  /// What this rank held and moved.
  struct Traffic
  {
    std::uint64_t Own = 0, Ghosts = 0, BytesMoved = 0;
    double GhostWidth = 0.0;
    int Rounds = 0; ///< ghost exchanges (a second when the kernels reach further than planned)
  };

  static raysuite::fluid::KernelSummary Compute(vtkMultiProcessController* controller,
    const Particles& particles, bool velocity, const raysuite::fluid::KernelSettings& settings,
    const Allocate& allocate, Traffic& traffic);
};

#endif
