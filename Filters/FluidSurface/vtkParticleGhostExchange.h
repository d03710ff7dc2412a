// SPDX-License-Identifier: BSD-3-Clause
#ifndef vtkParticleGhostExchange_h
#define vtkParticleGhostExchange_h

#include <cstddef>
#include <vector>

class vtkMultiProcessController;

/// Copies other ranks' particles that lie near this rank's particles, so that
/// neighbourhood queries near a partition border see what one rank holding
/// all data would see. Collective: every rank calls it with the same width.
class vtkParticleGhostExchange
{
public:
  explicit vtkParticleGhostExchange(vtkMultiProcessController* controller);

  /// `xyz` holds this rank's `owned` points (x, y, z each); appends the
  /// points of other ranks within `width` of the owned points' bounding box
  /// and returns how many were appended. Any previous ghosts are dropped.
  std::size_t Exchange(std::vector<double>& xyz, std::size_t owned, double width) const;

private:
  vtkMultiProcessController* Controller;
};

#endif
