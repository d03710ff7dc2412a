// SPDX-License-Identifier: BSD-3-Clause
#ifndef vtkFluidSurfaceDomainExchange_h
#define vtkFluidSurfaceDomainExchange_h

#include "SpatialPartition.h"
#include "SurfaceKernels.h"

#include <cstdint>

class vtkMultiProcessController;

/// The sort-last split of the Fluid Surface over the ranks that render one
/// view: the ranks' kernels partition space into one box per rank
/// (raysuite::fluid::SpatialPartition), and every kernel and inner sphere moves to
/// each rank whose box it reaches (one MPI all-to-all). A rank then holds
/// its own kernels plus the ghosts that reach into its box, never all of
/// them. Collective; not a vtkObject, a value the mapper keeps.
class vtkFluidSurfaceDomainExchange
{
public:
  /// What this rank ray casts and what the exchange cost it.
  struct Result
  {
    raysuite::fluid::SurfaceKernels Kernels; ///< own + ghosts, AverageH as given
    raysuite::fluid::SpatialPartition::Box Domain{ 0.0, -1.0, 0.0, -1.0, 0.0, -1.0 };
    std::uint64_t OwnKernels = 0, GhostKernels = 0;
    std::uint64_t BytesMoved = 0; ///< sent to and received from other ranks
  };

  /// local: this rank's kernels (consumed), with the same
  /// AttributeComponents on every rank; margin: how far outside its box a rank also needs the
  /// kernels (the reach of its ambient occlusion rays). Empty everywhere:
  /// an empty result with an empty domain.
  static Result Exchange(vtkMultiProcessController* controller,
    raysuite::fluid::SurfaceKernels&& local, double margin = 0.0);

private:
  static raysuite::fluid::SpatialPartition::Box GlobalBounds(
    vtkMultiProcessController* controller, const raysuite::fluid::SurfaceKernels& local);
};

#endif
