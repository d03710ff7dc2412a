#pragma once
// One tile of one rendered frame, as grabbed from the renderer: packed RGBA,
// even-sized (edge pixels repeated) for the encoders' 4:2:0 sampling.
#include <cstdint>
#include <vector>

namespace raysuite::video {

struct GrabbedTile {
  std::uint64_t frameNumber = 0;
  /// Bumped whenever the tile's pixels differ from the previous grab, so a
  /// pipeline that dropped frames still knows what it last encoded.
  std::uint64_t contentVersion = 0;
  int width = 0, height = 0;  // encoded size (even)
  int visibleWidth = 0, visibleHeight = 0;  // the tile's own size
  int x = 0, y = 0;                         // its place in the view
  int viewWidth = 0, viewHeight = 0;
  std::int64_t grabbedNs = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4
};

/// Steady-clock nanoseconds (CLOCK_MONOTONIC: one clock for all processes on a host).
std::int64_t NowNs();

}  // namespace raysuite::video
