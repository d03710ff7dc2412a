#include "VideoCodec.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace raysuite::video
{

const char* CodecName(Codec codec)
{
  return codec == Codec::HEVC ? "hevc" : "h264";
}

Codec ParseCodec(const std::string& name)
{
  std::string lower(name);
  std::transform(
    lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower == "h264" || lower == "avc" || lower == "h.264")
  {
    return Codec::H264;
  }
  if (lower == "hevc" || lower == "h265" || lower == "h.265")
  {
    return Codec::HEVC;
  }
  throw std::invalid_argument("unknown video codec '" + name + "' (use h264 or hevc)");
}

} // namespace raysuite::video
