#pragma once
// Colour conversion between the renderer's RGBA and the codecs' YUV.
// RGBA <-> I420/NV12 (BT.601 limited range) go through libyuv, whose SIMD
// row functions convert 1080p in about 0.35 ms on one core where
// libswscale takes 5 ms on two (measured in
// `raysuite_video_benchmark convert`); any other pair through libswscale
// with slice threads.
#include "VideoFrame.h"

struct SwsContext;

namespace raysuite::video
{

/// Which library converts: libyuv where it can (Fastest), or always
/// libswscale (the peer the benchmark and tests measure libyuv against).
enum class ConversionLibrary
{
  Fastest,
  Libswscale
};

class PixelConverter
{
public:
  /// threads = 0: one per core (libswscale only). BT.601 limited range, as
  /// the encoders signal.
  PixelConverter(int width, int height, int sourceFormat, int targetFormat, int threads = 0,
    ConversionLibrary library = ConversionLibrary::Fastest);
  ~PixelConverter();
  PixelConverter(const PixelConverter&) = delete;
  PixelConverter& operator=(const PixelConverter&) = delete;

  /// Converts `source` into `target` (both already allocated, this size).
  void Convert(const AVFrame& source, AVFrame& target);
  /// Converts into a new frame of the target format.
  VideoFrame Convert(const AVFrame& source);

  int GetWidth() const { return Width; }
  int GetHeight() const { return Height; }
  int GetSourceFormat() const { return SourceFormat; }
  int GetTargetFormat() const { return TargetFormat; }

  /// "libyuv" or "libswscale".
  const char* Library() const;

private:
  enum class Route
  {
    Swscale,
    RgbaToI420,
    RgbaToNv12,
    I420ToRgba,
    Nv12ToRgba,
    I420ToNv12
  };
  PixelConverter::Route Route = Route::Swscale;
  SwsContext* Context = nullptr;
  int Width;
  int Height;
  int SourceFormat;
  int TargetFormat;
};

} // namespace raysuite::video
