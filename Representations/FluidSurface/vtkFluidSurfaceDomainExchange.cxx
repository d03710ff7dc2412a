// SPDX-License-Identifier: BSD-3-Clause
#include "vtkFluidSurfaceDomainExchange.h"

#include "Core/DomainKernels.h"
#include "vtkControllerRankReduction.h"

#include "vtkMPI.h"
#include "vtkMPICommunicator.h"
#include "vtkMPIController.h"
#include "vtkMultiProcessController.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <vector>

namespace
{
MPI_Comm CommunicatorOf(vtkMultiProcessController* controller)
{
  auto* mpi = vtkMPIController::SafeDownCast(controller);
  auto* communicator = mpi ? vtkMPICommunicator::SafeDownCast(mpi->GetCommunicator()) : nullptr;
  if (!communicator || !communicator->GetMPIComm())
  {
    throw std::runtime_error("the sort-last Fluid Surface needs an MPI controller");
  }
  return *communicator->GetMPIComm()->GetHandle();
}

/// Every rank's buffers[r] to rank r; returns what each rank sent here,
/// one after the other, with the offsets of each rank's part.
std::vector<double> AllToAll(MPI_Comm comm, const std::vector<std::vector<double>>& buffers,
  std::vector<int>& offsets, std::uint64_t& sent)
{
  const int ranks = int(buffers.size());
  int me = 0;
  MPI_Comm_rank(comm, &me);
  const std::size_t n = std::size_t(ranks);
  std::vector<int> sendCounts(n), sendOffsets(n, 0);
  std::vector<double> flat;
  for (int r = 0; r < ranks; ++r)
  {
    sendOffsets[std::size_t(r)] = int(flat.size());
    sendCounts[std::size_t(r)] = int(buffers[std::size_t(r)].size());
    flat.insert(flat.end(), buffers[std::size_t(r)].begin(), buffers[std::size_t(r)].end());
    sent += r == me ? 0 : sizeof(double) * buffers[std::size_t(r)].size();
  }
  std::vector<int> receiveCounts(n);
  MPI_Alltoall(sendCounts.data(), 1, MPI_INT, receiveCounts.data(), 1, MPI_INT, comm);
  offsets.assign(n + 1, 0);
  for (int r = 0; r < ranks; ++r)
  {
    offsets[std::size_t(r) + 1] = offsets[std::size_t(r)] + receiveCounts[std::size_t(r)];
  }
  std::vector<double> received(std::size_t(offsets.back()));
  MPI_Alltoallv(flat.data(), sendCounts.data(), sendOffsets.data(), MPI_DOUBLE, received.data(),
    receiveCounts.data(), offsets.data(), MPI_DOUBLE, comm);
  return received;
}
} // namespace

raysuite::SpatialPartition::Box vtkFluidSurfaceDomainExchange::GlobalBounds(
  vtkMultiProcessController* controller, const raysuite::SurfaceKernels& k)
{
  // Minima and negated maxima, reduced in one call.
  double local[6], global[6];
  std::fill_n(local, 6, std::numeric_limits<double>::max());
  auto add = [&local](const double* c, const double* half) {
    for (int a = 0; a < 3; ++a)
    {
      local[a] = std::min(local[a], c[a] - half[a]);
      local[3 + a] = std::min(local[3 + a], -(c[a] + half[a]));
    }
  };
  for (std::size_t i = 0; i < k.GetNumberOfKernels(); ++i)
  {
    add(&k.Center[3 * i], &k.Extent[3 * i]);
  }
  for (std::size_t i = 0; i < k.GetNumberOfSpheres(); ++i)
  {
    const double r[3] = { k.SphereRadius[i], k.SphereRadius[i], k.SphereRadius[i] };
    add(&k.SphereCenter[3 * i], r);
  }
  controller->AllReduce(local, global, 6, vtkCommunicator::MIN_OP);
  return { global[0], -global[3], global[1], -global[4], global[2], -global[5] };
}

vtkFluidSurfaceDomainExchange::Result vtkFluidSurfaceDomainExchange::Exchange(
  vtkMultiProcessController* controller, const raysuite::SurfaceKernels& local)
{
  Result result;
  result.Kernels.AverageH = local.AverageH;
  result.Kernels.AttributeComponents = local.AttributeComponents;
  const raysuite::SpatialPartition::Box bounds = GlobalBounds(controller, local);
  if (!(bounds[0] <= bounds[1]))
  {
    return result; // no kernels on any rank
  }
  // The partition balances kernels and spheres by their centres.
  std::vector<double> centres(local.Center);
  centres.insert(centres.end(), local.SphereCenter.begin(), local.SphereCenter.end());
  const vtkControllerRankReduction ranks(controller);
  const raysuite::SpatialPartition partition = raysuite::SpatialPartition::Build(
    centres.data(), centres.size() / 3, bounds, ranks.GetNumberOfRanks(), ranks);
  std::vector<double>().swap(centres);
  result.Domain = partition.GetBox(ranks.GetRank());

  std::vector<int> offsets;
  const std::vector<double> received =
    AllToAll(CommunicatorOf(controller), raysuite::DomainKernels::Split(local, partition), offsets, result.BytesSent);
  for (std::size_t r = 0; r + 1 < offsets.size(); ++r)
  {
    const std::size_t size = std::size_t(offsets[r + 1] - offsets[r]);
    raysuite::DomainKernels::Append(received.data() + offsets[r], size, result.Kernels);
    result.BytesReceived += int(r) == ranks.GetRank() ? 0 : sizeof(double) * size;
  }
  result.GhostKernels = raysuite::DomainKernels::CountOutside(result.Kernels, result.Domain);
  result.OwnKernels = result.Kernels.GetNumberOfKernels() - result.GhostKernels;
  return result;
}
