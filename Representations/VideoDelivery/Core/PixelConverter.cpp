#include "PixelConverter.h"

#include "LibavError.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <thread>

#include <libyuv/convert.h>
#include <libyuv/convert_argb.h>
#include <libyuv/convert_from.h>
#include <libyuv/convert_from_argb.h>

extern "C"
{
#include <libavutil/opt.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

namespace raysuite::video
{

PixelConverter::PixelConverter(
  int width, int height, int sourceFormat, int targetFormat, int threads, ConversionLibrary library)
  : Width(width)
  , Height(height)
  , SourceFormat(sourceFormat)
  , TargetFormat(targetFormat)
{
  if (width <= 0 || height <= 0)
  {
    throw std::invalid_argument(
      "pixel converter: empty image " + std::to_string(width) + "x" + std::to_string(height));
  }
  // libyuv's names give the 32-bit word's byte order: its "ABGR" is bytes
  // R, G, B, A in memory, the renderer's RGBA.
  if (library == ConversionLibrary::Libswscale)
  {
    Route = Route::Swscale;
  }
  else if (sourceFormat == AV_PIX_FMT_RGBA && targetFormat == AV_PIX_FMT_YUV420P)
  {
    Route = Route::RgbaToI420;
  }
  else if (sourceFormat == AV_PIX_FMT_RGBA && targetFormat == AV_PIX_FMT_NV12)
  {
    Route = Route::RgbaToNv12;
  }
  else if (sourceFormat == AV_PIX_FMT_YUV420P && targetFormat == AV_PIX_FMT_RGBA)
  {
    Route = Route::I420ToRgba;
  }
  else if (sourceFormat == AV_PIX_FMT_NV12 && targetFormat == AV_PIX_FMT_RGBA)
  {
    Route = Route::Nv12ToRgba;
  }
  else if (sourceFormat == AV_PIX_FMT_YUV420P && targetFormat == AV_PIX_FMT_NV12)
  {
    Route = Route::I420ToNv12;
  }
  if (Route != Route::Swscale)
  {
    return;
  }
  if (threads <= 0)
  {
    threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  }
  Context = sws_alloc_context();
  if (!Context)
  {
    throw std::bad_alloc();
  }
  // Same size in and out: the flag only picks the chroma filter. Threads
  // split the picture into slices (sws_scale_frame is the threaded entry).
  av_opt_set_int(Context, "srcw", width, 0);
  av_opt_set_int(Context, "srch", height, 0);
  av_opt_set_int(Context, "src_format", sourceFormat, 0);
  av_opt_set_int(Context, "dstw", width, 0);
  av_opt_set_int(Context, "dsth", height, 0);
  av_opt_set_int(Context, "dst_format", targetFormat, 0);
  av_opt_set_int(Context, "sws_flags", SWS_BILINEAR, 0);
  av_opt_set_int(Context, "threads", threads, 0);
  int status = sws_init_context(Context, nullptr, nullptr);
  if (status < 0)
  {
    sws_freeContext(Context);
    throw std::runtime_error(std::string("libswscale cannot convert ") +
      av_get_pix_fmt_name(static_cast<AVPixelFormat>(sourceFormat)) + " to " +
      av_get_pix_fmt_name(static_cast<AVPixelFormat>(targetFormat)));
  }
}

PixelConverter::~PixelConverter()
{
  sws_freeContext(Context);
}

const char* PixelConverter::Library() const
{
  return Route == Route::Swscale ? "libswscale" : "libyuv";
}

void PixelConverter::Convert(const AVFrame& source, AVFrame& target)
{
  if (source.width != Width || source.height != Height || source.format != SourceFormat)
  {
    throw std::invalid_argument(
      "pixel converter: frame does not match the converter's size or format");
  }
  if (target.width != Width || target.height != Height || target.format != TargetFormat)
  {
    throw std::invalid_argument(
      "pixel converter: target frame does not match the converter's size or format");
  }
  const std::uint8_t* const* in = source.data;
  const int* is = source.linesize;
  std::uint8_t* const* out = target.data;
  const int* os = target.linesize;
  int status = 0;
  switch (Route)
  {
    case Route::RgbaToI420:
      status = libyuv::ABGRToI420(
        in[0], is[0], out[0], os[0], out[1], os[1], out[2], os[2], Width, Height);
      break;
    case Route::RgbaToNv12:
      status = libyuv::ABGRToNV12(in[0], is[0], out[0], os[0], out[1], os[1], Width, Height);
      break;
    case Route::I420ToRgba:
      status =
        libyuv::I420ToABGR(in[0], is[0], in[1], is[1], in[2], is[2], out[0], os[0], Width, Height);
      break;
    case Route::Nv12ToRgba:
      status = libyuv::NV12ToABGR(in[0], is[0], in[1], is[1], out[0], os[0], Width, Height);
      break;
    case Route::I420ToNv12:
      status = libyuv::I420ToNV12(
        in[0], is[0], in[1], is[1], in[2], is[2], out[0], os[0], out[1], os[1], Width, Height);
      break;
    case Route::Swscale:
      status = sws_scale_frame(Context, &target, &source);
      break;
  }
  if (Route != Route::Swscale && status != 0)
  {
    throw std::runtime_error("libyuv conversion failed");
  }
  if (status < 0)
  {
    throw std::runtime_error("libswscale conversion failed: " + LibavErrorText(status));
  }
}

VideoFrame PixelConverter::Convert(const AVFrame& source)
{
  VideoFrame target = AllocateVideoFrame(Width, Height, TargetFormat);
  Convert(source, *target);
  return target;
}

} // namespace raysuite::video
