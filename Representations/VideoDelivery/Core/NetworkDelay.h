#pragma once
// Simulated network delay with jitter (thesis 6.5.2): each frame is held
// back by delay +- jitter (uniform) before it is sent, in order, through a
// buffer large enough not to block the encoder. Off unless asked for; when
// off the pipeline has no delay stage at all.
#include <cstdint>
#include <random>

namespace raysuite::video
{

struct NetworkDelaySettings
{
  double DelayMs = 0;
  double JitterMs = 0;
  unsigned Seed = 1;
  bool Enabled() const { return DelayMs > 0 || JitterMs > 0; }
};

class NetworkDelay
{
public:
  explicit NetworkDelay(const NetworkDelaySettings& settings);
  /// When a frame ready at `readyNs` may leave: never before the previous
  /// frame (TCP keeps the order).
  std::int64_t DueNs(std::int64_t readyNs);

private:
  NetworkDelaySettings Settings;
  std::mt19937 Random;
  std::int64_t LastDue = 0;
};

} // namespace raysuite::video
