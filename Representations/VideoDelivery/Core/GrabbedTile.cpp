#include "GrabbedTile.h"

#include <chrono>

namespace raysuite::video {

std::int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
    .count();
}

}  // namespace raysuite::video
