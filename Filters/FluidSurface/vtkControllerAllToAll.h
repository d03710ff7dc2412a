// SPDX-License-Identifier: BSD-3-Clause
#ifndef vtkControllerAllToAll_h
#define vtkControllerAllToAll_h

#include <cstdint>
#include <vector>

class vtkMultiProcessController;

/// MPI's all-to-all of doubles over ParaView's controller: every rank sends
/// buffers[r] to rank r. The particle and kernel exchanges of FluidSurface
/// (redistribution, ghosts, sort-last domains) are all this one pattern.
/// Not a vtkObject.
class vtkControllerAllToAll
{
public:
  /// Collective. Returns what the other ranks sent here, rank after rank,
  /// with offsets[s] .. offsets[s + 1] the part of rank s (empty for this
  /// rank: buffers[this rank] stays where it is, uncopied, for the caller;
  /// the other buffers are freed once sent). Adds the bytes sent to and
  /// received from other ranks to moved.
  static std::vector<double> Exchange(vtkMultiProcessController* controller,
    std::vector<std::vector<double>>& buffers, std::vector<int>& offsets, std::uint64_t& moved);
};

#endif
