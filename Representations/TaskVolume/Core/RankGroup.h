// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <mpi.h>

namespace raysuite::tv
{

/// The MPI ranks a volume is rendered over: a duplicate of the caller's
/// communicator, so a frame's messages never meet anyone else's (ParaView's
/// own traffic on the world communicator included). Creating and destroying
/// one is collective. All its communication happens on the thread that
/// renders, so MPI_THREAD_FUNNELED (what ParaView initialises) is enough.
class RankGroup
{
public:
  explicit RankGroup(MPI_Comm comm);
  ~RankGroup();
  RankGroup(const RankGroup&) = delete;
  RankGroup& operator=(const RankGroup&) = delete;

  MPI_Comm Comm() const { return Communicator; }
  int Rank() const { return MyRank; }
  int Size() const { return Ranks; }
  /// Ranks of the group on this machine: the cores are shared among them.
  int RanksOnThisNode() const { return NodeRanks; }
  /// Render threads per rank by default: this machine's cores over its ranks.
  int DefaultThreads() const;

private:
  MPI_Comm Communicator = MPI_COMM_NULL;
  int MyRank = 0, Ranks = 1, NodeRanks = 1;
};

} // namespace raysuite::tv
