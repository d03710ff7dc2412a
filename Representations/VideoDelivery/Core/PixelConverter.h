#pragma once
// Colour conversion between the renderer's RGBA and the codecs' YUV, through
// libswscale with slice threads (at 1080p it costs as much as the encode).
#include "VideoFrame.h"

struct SwsContext;

namespace raysuite::video {

class PixelConverter {
public:
  /// threads = 0: one per core. BT.601 limited range, as the encoders signal.
  PixelConverter(int width, int height, int sourceFormat, int targetFormat, int threads = 0);
  ~PixelConverter();
  PixelConverter(const PixelConverter&) = delete;
  PixelConverter& operator=(const PixelConverter&) = delete;

  /// Converts `source` into `target` (both already allocated, this size).
  void Convert(const AVFrame& source, AVFrame& target);
  /// Converts into a new frame of the target format.
  VideoFrame Convert(const AVFrame& source);

  int Width() const { return Width_; }
  int Height() const { return Height_; }
  int SourceFormat() const { return SourceFormat_; }
  int TargetFormat() const { return TargetFormat_; }

private:
  SwsContext* Context_ = nullptr;
  int Width_;
  int Height_;
  int SourceFormat_;
  int TargetFormat_;
};

}  // namespace raysuite::video
