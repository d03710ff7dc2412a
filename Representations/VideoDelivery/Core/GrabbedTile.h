#pragma once
// One tile of one rendered frame, as grabbed from the renderer: converted
// to I420 right away (libyuv converts faster than the RGBA could be copied),
// even-sized (edge pixels repeated) for the encoders' 4:2:0 sampling.
#include "VideoFrame.h"

#include <cstdint>

namespace raysuite::video
{

struct GrabbedTile
{
  std::uint64_t FrameNumber = 0;
  /// Bumped whenever the tile's pixels differ from the previous grab, so a
  /// pipeline that dropped frames still knows what it last encoded.
  std::uint64_t ContentVersion = 0;
  int Width = 0, Height = 0;               // encoded size (even)
  int VisibleWidth = 0, VisibleHeight = 0; // the tile's own size
  int X = 0, Y = 0;                        // its place in the view
  int ViewWidth = 0, ViewHeight = 0;
  std::int64_t GrabbedNs = 0;   // the renderer handed the picture over
  std::int64_t ConvertedNs = 0; // ... and it is in `Yuv`
  VideoFrame Yuv;               // I420, width x height
};

/// Whether two I420 pictures of one size have the same samples.
bool SamePicture(const AVFrame& a, const AVFrame& b);

/// Steady-clock nanoseconds (CLOCK_MONOTONIC: one clock for all processes on a host).
std::int64_t NowNs();

} // namespace raysuite::video
