#include "EncoderSelection.h"

#include <cstdlib>
#include <stdexcept>

namespace raysuite::video
{

std::vector<std::string> EncoderCandidates(Codec codec, const std::string& override)
{
  std::vector<std::string> order = codec == Codec::HEVC
    ? std::vector<std::string>{ "hevc_nvenc", "hevc_vaapi", "hevc_qsv", "libx265" }
    : std::vector<std::string>{ "h264_nvenc", "h264_vaapi", "h264_qsv", "libx264" };
  std::string wanted = override;
  if (wanted.empty())
  {
    if (const char* env = std::getenv("RAYSUITE_VIDEO_ENCODER"))
    {
      wanted = env;
    }
  }
  if (!wanted.empty())
  {
    // The chosen one alone, then the software encoder if it fails to open.
    std::vector<std::string> chosen{ wanted };
    if (wanted != order.back())
    {
      chosen.push_back(order.back());
    }
    return chosen;
  }
  return order;
}

std::vector<std::string> DecoderCandidates(Codec codec)
{
  return codec == Codec::HEVC ? std::vector<std::string>{ "hevc_cuvid", "hevc" }
                              : std::vector<std::string>{ "h264_cuvid", "h264" };
}

std::string SelectFirstThatOpens(const std::vector<std::string>& candidates,
  const std::function<bool(const std::string&, std::string& reason)>& tryOpen,
  const std::function<void(const std::string&, const std::string&)>& onRefused)
{
  std::string reasons;
  for (const std::string& name : candidates)
  {
    std::string reason;
    if (tryOpen(name, reason))
    {
      return name;
    }
    if (onRefused && reason != "not compiled in")
    {
      onRefused(name, reason);
    }
    reasons += (reasons.empty() ? "" : "; ") + name + ": " + reason;
  }
  throw std::runtime_error("no video encoder/decoder could be opened (" + reasons + ")");
}

} // namespace raysuite::video
