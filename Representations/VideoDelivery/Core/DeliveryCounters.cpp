#include "DeliveryCounters.h"

#include <fstream>
#include <sstream>

namespace raysuite::video {

DeliveryCounters& DeliveryCounters::operator+=(const DeliveryCounters& other) {
  tiledFrames += other.tiledFrames;
  broadcastFrames += other.broadcastFrames;
  pixelsFromCompositor += other.pixelsFromCompositor;
  pictureBytesReceived += other.pictureBytesReceived;
  compositorBytesSent += other.compositorBytesSent;
  framesEncoded += other.framesEncoded;
  encodeNs += other.encodeNs;
  peakResidentBytes += other.peakResidentBytes;
  return *this;
}

std::array<std::uint64_t, DeliveryCounters::kFields> DeliveryCounters::ToArray() const {
  return {tiledFrames, broadcastFrames, pixelsFromCompositor, pictureBytesReceived, compositorBytesSent,
    framesEncoded, encodeNs, peakResidentBytes};
}

DeliveryCounters DeliveryCounters::FromArray(const std::uint64_t* v) {
  DeliveryCounters c;
  c.tiledFrames = v[0];
  c.broadcastFrames = v[1];
  c.pixelsFromCompositor = v[2];
  c.pictureBytesReceived = v[3];
  c.compositorBytesSent = v[4];
  c.framesEncoded = v[5];
  c.encodeNs = v[6];
  c.peakResidentBytes = v[7];
  return c;
}

std::string RankCountersJson(const std::vector<DeliveryCounters>& ranks, const std::vector<std::string>& tiles) {
  std::ostringstream out;
  out << "[";
  for (std::size_t r = 0; r < ranks.size(); ++r) {
    const DeliveryCounters& c = ranks[r];
    out << (r ? "," : "") << "{\"rank\":" << r << ",\"tile\":\"" << (r < tiles.size() ? tiles[r] : std::string())
        << "\",\"tiled_frames\":" << c.tiledFrames << ",\"broadcast_frames\":" << c.broadcastFrames
        << ",\"pixels_from_compositor\":" << c.pixelsFromCompositor
        << ",\"picture_bytes_received\":" << c.pictureBytesReceived
        << ",\"compositor_bytes_sent\":" << c.compositorBytesSent << ",\"frames_encoded\":" << c.framesEncoded
        << ",\"encode_ns\":" << c.encodeNs << ",\"peak_resident_bytes\":" << c.peakResidentBytes << "}";
  }
  out << "]";
  return out.str();
}

std::uint64_t PeakResidentBytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) {
      std::istringstream fields(line.substr(6));
      std::uint64_t kib = 0;
      fields >> kib;
      return kib * 1024;
    }
  }
  return 0;
}

}  // namespace raysuite::video
