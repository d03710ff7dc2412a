// SPDX-License-Identifier: BSD-3-Clause
#include "RankGroup.h"

#include <tbb/info.h>

#include <algorithm>
#include <stdexcept>

namespace raysuite::tv
{

RankGroup::RankGroup(MPI_Comm comm)
{
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized)
    throw std::runtime_error("MPI is not initialised");
  MPI_Comm_dup(comm, &Communicator);
  MPI_Comm_rank(Communicator, &MyRank);
  MPI_Comm_size(Communicator, &Ranks);
  MPI_Comm node;
  MPI_Comm_split_type(Communicator, MPI_COMM_TYPE_SHARED, MyRank, MPI_INFO_NULL, &node);
  MPI_Comm_size(node, &NodeRanks);
  MPI_Comm_free(&node);
}

RankGroup::~RankGroup()
{
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized && Communicator != MPI_COMM_NULL)
    MPI_Comm_free(&Communicator);
}

int RankGroup::DefaultThreads() const
{
  return std::max(1, tbb::info::default_concurrency() / std::max(1, NodeRanks));
}

} // namespace raysuite::tv
