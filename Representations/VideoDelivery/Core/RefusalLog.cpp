#include "RefusalLog.h"

#include <algorithm>
#include <cctype>
#include <iterator>

namespace raysuite::video {

void RefusalLog::Refuse(const std::string& peer, const std::string& reason) {
  std::string kind;
  std::copy_if(reason.begin(), reason.end(), std::back_inserter(kind), [](unsigned char c) { return !std::isdigit(c); });
  std::string line;
  {
    std::lock_guard<std::mutex> lock(Mutex_);
    const auto now = std::chrono::steady_clock::now();
    auto found = Kinds_.find(kind);
    if (found != Kinds_.end() && now - found->second.logged < Quiet_) {
      ++found->second.unlogged;
      return;
    }
    if (Kinds_.size() >= 256) {
      Kinds_.clear();  // reasons that vary beyond their numbers: forget, do not grow
    }
    Kind& k = Kinds_[kind];
    line = "video stream: refused " + peer + ": " + reason;
    if (k.unlogged > 0) {
      line += " (and " + std::to_string(k.unlogged) + " more refused so since the last report)";
    }
    k = Kind{now, 0};
  }
  if (Log_) {
    Log_(line);
  }
}

}  // namespace raysuite::video
