#include "RefusalLog.h"

#include <algorithm>
#include <cctype>
#include <iterator>

namespace raysuite::video
{

void RefusalLog::Refuse(const std::string& peer, const std::string& reason)
{
  std::string kind;
  std::copy_if(reason.begin(), reason.end(), std::back_inserter(kind),
    [](unsigned char c) { return !std::isdigit(c); });
  std::string line;
  {
    std::lock_guard<std::mutex> lock(Mutex);
    const auto now = std::chrono::steady_clock::now();
    auto found = Kinds.find(kind);
    if (found != Kinds.end() && now - found->second.Logged < Quiet)
    {
      ++found->second.Unlogged;
      return;
    }
    if (Kinds.size() >= 256)
    {
      Kinds.clear(); // reasons that vary beyond their numbers: forget, do not grow
    }
    Kind& k = Kinds[kind];
    line = "video stream: refused " + peer + ": " + reason;
    if (k.Unlogged > 0)
    {
      line += " (and " + std::to_string(k.Unlogged) + " more refused so since the last report)";
    }
    k = Kind{ now, 0 };
  }
  if (Log)
  {
    Log(line);
  }
}

} // namespace raysuite::video
