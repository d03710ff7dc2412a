#pragma once
// What one rank's multi-rank delivery moved and did for the pictures it
// streamed (issue 25): pixels taken from the compositor, bytes moved between
// ranks, encode time of its tile. Plain integers, so that ranks can gather
// them as an array, and totals are sums (operator+=).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace raysuite::video
{

struct DeliveryCounters
{
  /// Pictures this rank streamed that came as its own tile from the
  /// compositor, and as the whole frame broadcast from rank 0.
  std::uint64_t TiledFrames = 0;
  std::uint64_t BroadcastFrames = 0;
  /// Pixels of the composited images this rank took from the compositor
  /// (its tile; rank 0's whole frame on the broadcast path).
  std::uint64_t PixelsFromCompositor = 0;
  /// Bytes of the picture this rank received from other ranks after
  /// compositing (the broadcast of the whole frame; none with tiles).
  std::uint64_t PictureBytesReceived = 0;
  /// Bytes IceT says this rank sent while compositing the pictures streamed
  /// (ICET_BYTES_SENT of their renders), on either path.
  std::uint64_t CompositorBytesSent = 0;
  /// Frames this rank's encoders encoded and the time they took (its tile).
  std::uint64_t FramesEncoded = 0;
  std::uint64_t EncodeNs = 0;
  /// This process's peak resident memory (VmHWM), as of the last push.
  std::uint64_t PeakResidentBytes = 0;

  static constexpr std::size_t Fields = 8;

  /// Sums every field (PeakResidentBytes too: a total over ranks).
  DeliveryCounters& operator+=(const DeliveryCounters& other);
  std::array<std::uint64_t, Fields> ToArray() const;
  static DeliveryCounters FromArray(const std::uint64_t* values);
};

/// The ranks' counters as JSON, one object per rank with its tile
/// ("x y width height"): what the pvpython API returns.
std::string RankCountersJson(
  const std::vector<DeliveryCounters>& ranks, const std::vector<std::string>& tiles);

/// This process's VmHWM in bytes from /proc/self/status (0 where there is none).
std::uint64_t PeakResidentBytes();

} // namespace raysuite::video
