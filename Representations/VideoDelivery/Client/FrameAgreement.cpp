#include "FrameAgreement.h"

namespace raysuite::video
{

std::optional<std::uint64_t> FrameAgreement::Agree(
  std::optional<std::uint64_t> newest, const std::function<bool(std::uint64_t)>& complete)
{
  // Frame f travels as f + 1, so that 0 means "none yet".
  std::uint64_t local = newest ? *newest + 1 : 0, target = 0;
  MPI_Allreduce(&local, &target, 1, MPI_UINT64_T, MPI_MAX, Communicator);
  if (target == 0)
  {
    return std::nullopt;
  }
  int have = complete(target - 1) ? 1 : 0, all = 0;
  MPI_Allreduce(&have, &all, 1, MPI_INT, MPI_MIN, Communicator);
  if (!all)
  {
    return std::nullopt;
  }
  return target - 1;
}

bool FrameAgreement::AnyWants(bool stop)
{
  int local = stop ? 1 : 0, any = 0;
  MPI_Allreduce(&local, &any, 1, MPI_INT, MPI_MAX, Communicator);
  return any != 0;
}

} // namespace raysuite::video
