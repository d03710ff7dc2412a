#include "VideoFrame.h"

#include <stdexcept>
#include <string>

extern "C"
{
#include <libavutil/buffer.h>
#include <libavutil/pixfmt.h>
}

namespace raysuite::video
{

VideoFrame AllocateVideoFrame(int width, int height, int pixelFormat)
{
  VideoFrame frame(av_frame_alloc());
  if (!frame)
  {
    throw std::bad_alloc();
  }
  frame->width = width;
  frame->height = height;
  frame->format = pixelFormat;
  if (av_frame_get_buffer(frame.get(), 32) < 0)
  {
    throw std::runtime_error(
      "cannot allocate a " + std::to_string(width) + "x" + std::to_string(height) + " frame");
  }
  return frame;
}

namespace
{
void KeepCallerMemory(void*, uint8_t*) {}
} // namespace

VideoFrame WrapRgba(unsigned char* rgba, int width, int height, int rowStride)
{
  VideoFrame frame(av_frame_alloc());
  if (!frame)
  {
    throw std::bad_alloc();
  }
  // A buffer reference that never frees: libswscale refs its input frames,
  // and a frame without one would be copied.
  uint8_t* data = rgba;
  frame->buf[0] =
    av_buffer_create(data, static_cast<size_t>(rowStride) * height, KeepCallerMemory, nullptr, 0);
  if (!frame->buf[0])
  {
    throw std::bad_alloc();
  }
  frame->data[0] = data;
  frame->linesize[0] = rowStride;
  frame->width = width;
  frame->height = height;
  frame->format = AV_PIX_FMT_RGBA;
  return frame;
}

} // namespace raysuite::video
