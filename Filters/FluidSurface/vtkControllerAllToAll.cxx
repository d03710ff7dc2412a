// SPDX-License-Identifier: BSD-3-Clause
#include "vtkControllerAllToAll.h"

#include "vtkMPI.h"
#include "vtkMPICommunicator.h"
#include "vtkMPIController.h"
#include "vtkMultiProcessController.h"

#include <stdexcept>

namespace
{
MPI_Comm CommunicatorOf(vtkMultiProcessController* controller)
{
  auto* mpi = vtkMPIController::SafeDownCast(controller);
  auto* communicator = mpi ? vtkMPICommunicator::SafeDownCast(mpi->GetCommunicator()) : nullptr;
  if (!communicator || !communicator->GetMPIComm())
  {
    throw std::runtime_error("exchanging particles between ranks needs an MPI controller");
  }
  return *communicator->GetMPIComm()->GetHandle();
}
} // namespace

std::vector<double> vtkControllerAllToAll::Exchange(vtkMultiProcessController* controller,
  std::vector<std::vector<double>>& buffers, std::vector<int>& offsets, std::uint64_t& moved)
{
  const MPI_Comm comm = CommunicatorOf(controller);
  const std::size_t n = buffers.size();
  const std::size_t me = std::size_t(controller->GetLocalProcessId());
  std::vector<int> sendCounts(n, 0), sendOffsets(n, 0);
  std::vector<double> flat;
  for (std::size_t r = 0; r < n; ++r)
  {
    sendOffsets[r] = int(flat.size());
    if (r != me)
    {
      sendCounts[r] = int(buffers[r].size());
      flat.insert(flat.end(), buffers[r].begin(), buffers[r].end());
      moved += sizeof(double) * buffers[r].size();
      std::vector<double>().swap(buffers[r]);
    }
  }
  std::vector<int> receiveCounts(n);
  MPI_Alltoall(sendCounts.data(), 1, MPI_INT, receiveCounts.data(), 1, MPI_INT, comm);
  offsets.assign(n + 1, 0);
  for (std::size_t r = 0; r < n; ++r)
  {
    offsets[r + 1] = offsets[r] + receiveCounts[r];
    moved += sizeof(double) * std::size_t(receiveCounts[r]);
  }
  std::vector<double> received(std::size_t(offsets.back()));
  MPI_Alltoallv(flat.data(), sendCounts.data(), sendOffsets.data(), MPI_DOUBLE, received.data(),
    receiveCounts.data(), offsets.data(), MPI_DOUBLE, comm);
  return received;
}
