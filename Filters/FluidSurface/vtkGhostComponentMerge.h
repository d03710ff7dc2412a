// SPDX-License-Identifier: BSD-3-Clause
#ifndef vtkGhostComponentMerge_h
#define vtkGhostComponentMerge_h

#include "Core/ComponentMerge.h"

#include <vector>

class vtkMultiProcessController;

/// raysuite::fluid::ComponentMerge over MPI for ranks that hold their own particles
/// followed by ghosts: each ghost's component on this rank is joined with
/// the component its owner found for it, over all ranks (one union-find of
/// every rank's components, O(components + ghosts on the thick boundary)).
/// Not a vtkObject.
class vtkGhostComponentMerge : public raysuite::fluid::ComponentMerge
{
public:
  /// lent[r]: this rank's own particles it sent to rank r as ghosts, in the
  /// order sent; ghostOffsets[s] .. ghostOffsets[s + 1]: where the ghosts
  /// from rank s are among this rank's input particles, in the order rank
  /// s sent them.
  vtkGhostComponentMerge(vtkMultiProcessController* controller,
    std::vector<std::vector<std::size_t>> lent, std::vector<std::size_t> ghostOffsets);

  std::vector<std::int32_t> Merge(const std::vector<std::int32_t>& label,
    const std::vector<raysuite::fluid::ParticleOrderKey>& first, std::size_t& count) const override;

private:
  /// The owner's component of each ghost (-1 where not thick there).
  std::vector<std::int32_t> OwnersLabels(const std::vector<std::int32_t>& label) const;
  /// Every rank's doubles, rank after rank.
  std::vector<double> AllGathered(const std::vector<double>& mine) const;

  vtkMultiProcessController* Controller;
  std::vector<std::vector<std::size_t>> Lent;
  std::vector<std::size_t> GhostOffsets;
};

#endif
