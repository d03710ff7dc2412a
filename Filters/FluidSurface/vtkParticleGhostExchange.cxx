// SPDX-License-Identifier: BSD-3-Clause
#include "vtkParticleGhostExchange.h"

#include "vtkMPICommunicator.h"
#include "vtkMPIController.h"
#include "vtkMultiProcessController.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace
{
constexpr int GhostTag = 48151;
}

vtkParticleGhostExchange::vtkParticleGhostExchange(vtkMultiProcessController* controller)
  : Controller(controller)
{
}

std::size_t vtkParticleGhostExchange::Exchange(
  std::vector<double>& xyz, std::size_t owned, double width) const
{
  xyz.resize(3 * owned);
  const int ranks = this->Controller ? this->Controller->GetNumberOfProcesses() : 1;
  if (ranks < 2)
  {
    return 0;
  }
  auto* mpi = vtkMPIController::SafeDownCast(this->Controller);
  if (!mpi)
  {
    throw std::runtime_error("ghost exchange across ranks needs an MPI controller");
  }
  const int me = this->Controller->GetLocalProcessId();

  // Everybody's bounds (an empty rank has an inverted box nothing falls in).
  double box[6] = { std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
    std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
    std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity() };
  for (std::size_t i = 0; i < owned; ++i)
  {
    for (int a = 0; a < 3; ++a)
    {
      box[2 * a] = std::min(box[2 * a], xyz[3 * i + a]);
      box[2 * a + 1] = std::max(box[2 * a + 1], xyz[3 * i + a]);
    }
  }
  std::vector<double> boxes(6 * ranks);
  this->Controller->AllGather(box, boxes.data(), 6);

  std::vector<std::vector<double>> outgoing(ranks);
  for (int r = 0; r < ranks; ++r)
  {
    const double* b = &boxes[6 * r];
    if (r == me || !(b[0] <= b[1]))
    {
      continue;
    }
    for (std::size_t i = 0; i < owned; ++i)
    {
      const double* p = &xyz[3 * i];
      if (p[0] >= b[0] - width && p[0] <= b[1] + width && p[1] >= b[2] - width &&
        p[1] <= b[3] + width && p[2] >= b[4] - width && p[2] <= b[5] + width)
      {
        outgoing[r].insert(outgoing[r].end(), p, p + 3);
      }
    }
  }

  // sizes[s * ranks + r]: how many doubles rank s sends to rank r.
  std::vector<vtkIdType> mySizes(ranks), sizes(ranks * ranks);
  for (int r = 0; r < ranks; ++r)
  {
    mySizes[r] = vtkIdType(outgoing[r].size());
  }
  this->Controller->AllGather(mySizes.data(), sizes.data(), ranks);

  std::vector<vtkMPICommunicator::Request> requests(ranks);
  for (int r = 0; r < ranks; ++r)
  {
    if (r != me && !outgoing[r].empty())
    {
      mpi->NoBlockSend(outgoing[r].data(), int(outgoing[r].size()), r, GhostTag, requests[r]);
    }
  }
  std::size_t received = 0;
  for (int s = 0; s < ranks; ++s)
  {
    const vtkIdType n = sizes[std::size_t(s) * ranks + me];
    if (s == me || n == 0)
    {
      continue;
    }
    const std::size_t at = xyz.size();
    xyz.resize(at + std::size_t(n));
    this->Controller->Receive(xyz.data() + at, n, s, GhostTag);
    received += std::size_t(n) / 3;
  }
  for (int r = 0; r < ranks; ++r)
  {
    if (r != me && !outgoing[r].empty())
    {
      requests[r].Wait();
    }
  }
  return received;
}
