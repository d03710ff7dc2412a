#include "PixelConverter.h"

#include "LibavError.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <thread>

extern "C" {
#include <libavutil/opt.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

namespace raysuite::video {

PixelConverter::PixelConverter(int width, int height, int sourceFormat, int targetFormat, int threads)
  : Width_(width), Height_(height), SourceFormat_(sourceFormat), TargetFormat_(targetFormat) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("pixel converter: empty image " + std::to_string(width) + "x" + std::to_string(height));
  }
  if (threads <= 0) {
    threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  }
  Context_ = sws_alloc_context();
  if (!Context_) {
    throw std::bad_alloc();
  }
  // Same size in and out: the flag only picks the chroma filter. Threads
  // split the picture into slices (sws_scale_frame is the threaded entry).
  av_opt_set_int(Context_, "srcw", width, 0);
  av_opt_set_int(Context_, "srch", height, 0);
  av_opt_set_int(Context_, "src_format", sourceFormat, 0);
  av_opt_set_int(Context_, "dstw", width, 0);
  av_opt_set_int(Context_, "dsth", height, 0);
  av_opt_set_int(Context_, "dst_format", targetFormat, 0);
  av_opt_set_int(Context_, "sws_flags", SWS_BILINEAR, 0);
  av_opt_set_int(Context_, "threads", threads, 0);
  int status = sws_init_context(Context_, nullptr, nullptr);
  if (status < 0) {
    sws_freeContext(Context_);
    throw std::runtime_error(std::string("libswscale cannot convert ") +
      av_get_pix_fmt_name(static_cast<AVPixelFormat>(sourceFormat)) + " to " +
      av_get_pix_fmt_name(static_cast<AVPixelFormat>(targetFormat)));
  }
}

PixelConverter::~PixelConverter() { sws_freeContext(Context_); }

void PixelConverter::Convert(const AVFrame& source, AVFrame& target) {
  if (source.width != Width_ || source.height != Height_ || source.format != SourceFormat_) {
    throw std::invalid_argument("pixel converter: frame does not match the converter's size or format");
  }
  int status = sws_scale_frame(Context_, &target, &source);
  if (status < 0) {
    throw std::runtime_error("libswscale conversion failed: " + LibavErrorText(status));
  }
}

VideoFrame PixelConverter::Convert(const AVFrame& source) {
  VideoFrame target = AllocateVideoFrame(Width_, Height_, TargetFormat_);
  Convert(source, *target);
  return target;
}

}  // namespace raysuite::video
