// SPDX-License-Identifier: BSD-3-Clause
#include "vtkFluidSurfaceDomainExchange.h"

#include "DomainKernels.h"
#include "vtkControllerAllToAll.h"
#include "vtkControllerRankReduction.h"

#include "vtkMultiProcessController.h"

#include <algorithm>
#include <limits>
#include <vector>

raysuite::fluid::SpatialPartition::Box vtkFluidSurfaceDomainExchange::GlobalBounds(
  vtkMultiProcessController* controller, const raysuite::fluid::SurfaceKernels& k)
{
  // Minima and negated maxima, reduced in one call.
  double local[6], global[6];
  std::fill_n(local, 6, std::numeric_limits<double>::max());
  auto add = [&local](const double* c, const double* half)
  {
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
  vtkMultiProcessController* controller, raysuite::fluid::SurfaceKernels&& local, double margin)
{
  Result result;
  result.Kernels.AverageH = local.AverageH;
  result.Kernels.AttributeComponents = local.AttributeComponents;
  const raysuite::fluid::SpatialPartition::Box bounds = GlobalBounds(controller, local);
  if (!(bounds[0] <= bounds[1]))
  {
    return result; // no kernels on any rank
  }
  // The partition balances kernels and spheres by their centres.
  std::vector<double> centres(local.Center);
  centres.insert(centres.end(), local.SphereCenter.begin(), local.SphereCenter.end());
  const vtkControllerRankReduction ranks(controller);
  const raysuite::fluid::SpatialPartition partition = raysuite::fluid::SpatialPartition::Build(
    centres.data(), centres.size() / 3, bounds, ranks.GetNumberOfRanks(), ranks);
  std::vector<double>().swap(centres);
  result.Domain = partition.GetBox(ranks.GetRank());

  std::vector<int> offsets;
  std::uint64_t moved = 0;
  // What stays is kept in place (one copy of the kernels), what others
  // need goes out.
  const int me = ranks.GetRank();
  std::vector<std::vector<double>> buffers =
    raysuite::fluid::DomainKernels::Split(local, partition, margin, me);
  raysuite::fluid::DomainKernels::KeepOverlapping(local, result.Domain, margin);
  result.Kernels = std::move(local);
  const std::vector<double> received =
    vtkControllerAllToAll::Exchange(controller, buffers, offsets, moved);
  for (std::size_t r = 0; r + 1 < offsets.size(); ++r)
  {
    if (offsets[r + 1] > offsets[r])
    {
      raysuite::fluid::DomainKernels::Append(
        received.data() + offsets[r], std::size_t(offsets[r + 1] - offsets[r]), result.Kernels);
    }
  }
  result.BytesMoved = moved;
  result.GhostKernels = raysuite::fluid::DomainKernels::CountOutside(result.Kernels, result.Domain);
  result.OwnKernels = result.Kernels.GetNumberOfKernels() - result.GhostKernels;
  return result;
}
