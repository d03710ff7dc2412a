#pragma once
// Owning handle of a libavutil AVFrame (reference counted planes), so that
// frames move between pipeline threads without copies.
#include <memory>

extern "C"
{
#include <libavutil/frame.h>
}

namespace raysuite::video
{

struct AVFrameDeleter
{
  void operator()(AVFrame* frame) const { av_frame_free(&frame); }
};
using VideoFrame = std::unique_ptr<AVFrame, AVFrameDeleter>;

/// A frame with its own planes of the given format and size (32-byte aligned).
VideoFrame AllocateVideoFrame(int width, int height, int pixelFormat);

/// A frame over caller-owned packed RGBA memory, as source or target of a
/// conversion (no copy; the memory must outlive the frame).
VideoFrame WrapRgba(unsigned char* rgba, int width, int height, int rowStride);

} // namespace raysuite::video
