#include "NetworkDelay.h"

#include <algorithm>

namespace raysuite::video {

NetworkDelay::NetworkDelay(const NetworkDelaySettings& settings) : Settings_(settings), Random_(settings.seed) {}

std::int64_t NetworkDelay::DueNs(std::int64_t readyNs) {
  std::uniform_real_distribution<double> jitter(-Settings_.jitterMs, Settings_.jitterMs);
  const double ms = std::max(0.0, Settings_.delayMs + jitter(Random_));
  LastDue_ = std::max(LastDue_, readyNs + static_cast<std::int64_t>(ms * 1e6));
  return LastDue_;
}

}  // namespace raysuite::video
