#pragma once
// Several client processes driving one tiled display agree on the frame to
// show (thesis 6.4): the newest frame any of them has complete, shown by all
// once all have it, so every tile of the wall flips to the same frame.
#include <mpi.h>

#include <cstdint>
#include <functional>
#include <optional>

namespace raysuite::video
{

class FrameAgreement
{
public:
  explicit FrameAgreement(MPI_Comm communicator)
    : Communicator(communicator)
  {
  }

  /// Collective. `newest`: this process's newest complete frame;
  /// `complete(f)`: whether it has frame f complete. Returns the frame all
  /// processes show now, or nothing (poll for more tiles and ask again).
  std::optional<std::uint64_t> Agree(
    std::optional<std::uint64_t> newest, const std::function<bool(std::uint64_t)>& complete);
  /// Collective: true when any process wants to stop.
  bool AnyWants(bool stop);

private:
  MPI_Comm Communicator;
};

} // namespace raysuite::video
