#include "DeliveryCounters.h"

#include <fstream>
#include <sstream>

namespace raysuite::video
{

DeliveryCounters& DeliveryCounters::operator+=(const DeliveryCounters& other)
{
  TiledFrames += other.TiledFrames;
  BroadcastFrames += other.BroadcastFrames;
  PixelsFromCompositor += other.PixelsFromCompositor;
  PictureBytesReceived += other.PictureBytesReceived;
  CompositorBytesSent += other.CompositorBytesSent;
  FramesEncoded += other.FramesEncoded;
  EncodeNs += other.EncodeNs;
  PeakResidentBytes += other.PeakResidentBytes;
  return *this;
}

std::array<std::uint64_t, DeliveryCounters::Fields> DeliveryCounters::ToArray() const
{
  return { TiledFrames, BroadcastFrames, PixelsFromCompositor, PictureBytesReceived,
    CompositorBytesSent, FramesEncoded, EncodeNs, PeakResidentBytes };
}

DeliveryCounters DeliveryCounters::FromArray(const std::uint64_t* v)
{
  DeliveryCounters c;
  c.TiledFrames = v[0];
  c.BroadcastFrames = v[1];
  c.PixelsFromCompositor = v[2];
  c.PictureBytesReceived = v[3];
  c.CompositorBytesSent = v[4];
  c.FramesEncoded = v[5];
  c.EncodeNs = v[6];
  c.PeakResidentBytes = v[7];
  return c;
}

std::string RankCountersJson(
  const std::vector<DeliveryCounters>& ranks, const std::vector<std::string>& tiles)
{
  std::ostringstream out;
  out << "[";
  for (std::size_t r = 0; r < ranks.size(); ++r)
  {
    const DeliveryCounters& c = ranks[r];
    out << (r ? "," : "") << "{\"rank\":" << r << ",\"tile\":\""
        << (r < tiles.size() ? tiles[r] : std::string()) << "\",\"tiled_frames\":" << c.TiledFrames
        << ",\"broadcast_frames\":" << c.BroadcastFrames
        << ",\"pixels_from_compositor\":" << c.PixelsFromCompositor
        << ",\"picture_bytes_received\":" << c.PictureBytesReceived
        << ",\"compositor_bytes_sent\":" << c.CompositorBytesSent
        << ",\"frames_encoded\":" << c.FramesEncoded << ",\"encode_ns\":" << c.EncodeNs
        << ",\"peak_resident_bytes\":" << c.PeakResidentBytes << "}";
  }
  out << "]";
  return out.str();
}

std::uint64_t PeakResidentBytes()
{
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
  {
    if (line.rfind("VmHWM:", 0) == 0)
    {
      std::istringstream fields(line.substr(6));
      std::uint64_t kib = 0;
      fields >> kib;
      return kib * 1024;
    }
  }
  return 0;
}

} // namespace raysuite::video
