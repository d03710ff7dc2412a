#include "VideoDecoder.h"

#include "EncoderSelection.h"
#include "LibavError.h"
#include "PixelConverter.h"

#include <algorithm>
#include <stdexcept>
#include <thread>

extern "C"
{
#include <libavcodec/avcodec.h>
#include <libavutil/pixfmt.h>
}

namespace raysuite::video
{

VideoDecoder::VideoDecoder(
  video::Codec codec, const std::string& decoder, Warning warn, int threads)
  : Codec(codec)
  , Threads(threads)
{
  QuietLibavLogOnce();
  Packet = av_packet_alloc();
  if (!Packet)
  {
    throw std::bad_alloc();
  }
  auto candidates =
    decoder.empty() ? DecoderCandidates(codec) : std::vector<std::string>{ decoder };
  try
  {
    Name = SelectFirstThatOpens(
      candidates,
      [this](const std::string& name, std::string& reason) { return Open(name, reason); },
      [&warn](const std::string& name, const std::string& reason)
      {
        if (warn)
        {
          warn("video decoder " + name + " did not open (" + reason + "), trying the next one");
        }
      });
  }
  catch (...)
  {
    av_packet_free(&Packet);
    throw;
  }
}

VideoDecoder::~VideoDecoder()
{
  avcodec_free_context(&Context);
  av_packet_free(&Packet);
}

bool VideoDecoder::Open(const std::string& name, std::string& reason)
{
  const AVCodec* codec = avcodec_find_decoder_by_name(name.c_str());
  if (!codec)
  {
    reason = "not compiled in";
    return false;
  }
  avcodec_free_context(&Context);
  Context = avcodec_alloc_context3(codec);
  if (!Context)
  {
    throw std::bad_alloc();
  }
  // Slice threads only: frame threads would hold frames back.
  Context->thread_type = FF_THREAD_SLICE;
  Context->thread_count =
    Threads > 0 ? Threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  Context->flags |= AV_CODEC_FLAG_LOW_DELAY;
  int status = avcodec_open2(Context, codec, nullptr);
  if (status < 0)
  {
    reason = LibavErrorText(status);
    avcodec_free_context(&Context);
    return false;
  }
  return true;
}

void VideoDecoder::LimitPixels(std::int64_t pixels)
{
  Context->max_pixels = pixels;
}

VideoFrame VideoDecoder::Decode(const std::uint8_t* data, std::size_t size)
{
  av_packet_unref(Packet);
  if (av_new_packet(Packet, static_cast<int>(size)) < 0)
  {
    throw std::bad_alloc();
  }
  std::copy(data, data + size, Packet->data);
  int status = avcodec_send_packet(Context, Packet);
  if (status < 0 && status != AVERROR(EAGAIN))
  {
    throw std::runtime_error(Name + " cannot decode this access unit: " + LibavErrorText(status));
  }
  VideoFrame picture(av_frame_alloc());
  VideoFrame last;
  while ((status = avcodec_receive_frame(Context, picture.get())) >= 0)
  {
    last = std::move(picture);
    picture.reset(av_frame_alloc());
  }
  if (status != AVERROR(EAGAIN) && status != AVERROR_EOF)
  {
    throw std::runtime_error(Name + " failed: " + LibavErrorText(status));
  }
  return last;
}

void VideoDecoder::ToRgba(const AVFrame& picture, std::uint8_t* rgba, int rowStride)
{
  if (!RgbaConverter || RgbaConverter->GetWidth() != picture.width ||
    RgbaConverter->GetHeight() != picture.height ||
    RgbaConverter->GetSourceFormat() != picture.format)
  {
    RgbaConverter = std::make_unique<PixelConverter>(
      picture.width, picture.height, picture.format, AV_PIX_FMT_RGBA, Threads);
  }
  VideoFrame target = WrapRgba(rgba, picture.width, picture.height, rowStride);
  RgbaConverter->Convert(picture, *target);
}

} // namespace raysuite::video
