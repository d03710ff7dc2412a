#pragma once
// One tile of one rendered frame, as grabbed from the renderer: converted
// to I420 right away (libyuv converts faster than the RGBA could be copied),
// even-sized (edge pixels repeated) for the encoders' 4:2:0 sampling.
#include "VideoFrame.h"

#include <cstdint>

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
  std::int64_t grabbedNs = 0;    // the renderer handed the picture over
  std::int64_t convertedNs = 0;  // ... and it is in `yuv`
  VideoFrame yuv;                // I420, width x height
};

/// Whether two I420 pictures of one size have the same samples.
bool SamePicture(const AVFrame& a, const AVFrame& b);

/// Steady-clock nanoseconds (CLOCK_MONOTONIC: one clock for all processes on a host).
std::int64_t NowNs();

}  // namespace raysuite::video
