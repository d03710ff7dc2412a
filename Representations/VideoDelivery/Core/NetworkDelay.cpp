#include "NetworkDelay.h"

#include <algorithm>

namespace raysuite::video
{

NetworkDelay::NetworkDelay(const NetworkDelaySettings& settings)
  : Settings(settings)
  , Random(settings.Seed)
{
}

std::int64_t NetworkDelay::DueNs(std::int64_t readyNs)
{
  std::uniform_real_distribution<double> jitter(-Settings.JitterMs, Settings.JitterMs);
  const double ms = std::max(0.0, Settings.DelayMs + jitter(Random));
  LastDue = std::max(LastDue, readyNs + static_cast<std::int64_t>(ms * 1e6));
  return LastDue;
}

} // namespace raysuite::video
