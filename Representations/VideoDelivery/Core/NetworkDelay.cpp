#include "NetworkDelay.h"

#include <algorithm>

namespace raysuite::video {

NetworkDelay::NetworkDelay(const NetworkDelaySettings& settings) : Settings(settings), Random(settings.seed) {}

std::int64_t NetworkDelay::DueNs(std::int64_t readyNs) {
  std::uniform_real_distribution<double> jitter(-Settings.jitterMs, Settings.jitterMs);
  const double ms = std::max(0.0, Settings.delayMs + jitter(Random));
  LastDue = std::max(LastDue, readyNs + static_cast<std::int64_t>(ms * 1e6));
  return LastDue;
}

}  // namespace raysuite::video
