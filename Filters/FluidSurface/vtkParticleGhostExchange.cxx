// SPDX-License-Identifier: BSD-3-Clause
#include "vtkParticleGhostExchange.h"

#include "vtkControllerAllToAll.h"
#include "vtkMultiProcessController.h"

#include <algorithm>
#include <cstdint>
#include <limits>

namespace
{
// Every rank's bounding box of its own particles (an empty rank's is
// inverted: nothing falls in it), 6 doubles a rank.
std::vector<double> BoxesOfAllRanks(
  vtkMultiProcessController* controller, const std::vector<double>& xyz, std::size_t owned)
{
  const double inf = std::numeric_limits<double>::infinity();
  double box[6] = { inf, -inf, inf, -inf, inf, -inf };
  for (std::size_t i = 0; i < owned; ++i)
  {
    for (int a = 0; a < 3; ++a)
    {
      box[2 * a] = std::min(box[2 * a], xyz[3 * i + a]);
      box[2 * a + 1] = std::max(box[2 * a + 1], xyz[3 * i + a]);
    }
  }
  std::vector<double> boxes(6 * std::size_t(controller->GetNumberOfProcesses()));
  controller->AllGather(box, boxes.data(), 6);
  return boxes;
}

// For each other rank, this rank's particles within width of its box.
std::vector<std::vector<double>> WithinReach(const std::vector<double>& xyz, std::size_t owned,
  const std::vector<double>& boxes, double width, int me)
{
  const int ranks = int(boxes.size() / 6);
  auto outgoing = std::vector<std::vector<double>>(std::size_t(ranks));
  for (int r = 0; r < ranks; ++r)
  {
    const double* b = &boxes[6 * std::size_t(r)];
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
        outgoing[std::size_t(r)].insert(outgoing[std::size_t(r)].end(), p, p + 3);
      }
    }
  }
  return outgoing;
}
} // namespace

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
  const std::vector<double> boxes = BoxesOfAllRanks(this->Controller, xyz, owned);
  std::vector<std::vector<double>> outgoing =
    WithinReach(xyz, owned, boxes, width, this->Controller->GetLocalProcessId());
  // One all-to-all; what comes back is rank after rank, as it was sent.
  std::vector<int> offsets;
  std::uint64_t moved = 0;
  const std::vector<double> ghosts =
    vtkControllerAllToAll::Exchange(this->Controller, outgoing, offsets, moved);
  xyz.insert(xyz.end(), ghosts.begin(), ghosts.end());
  return ghosts.size() / 3;
}
