#include "PngFile.h"

#include "LibavError.h"
#include "VideoFrame.h"

#include <fstream>
#include <stdexcept>

extern "C"
{
#include <libavcodec/avcodec.h>
}

namespace raysuite::video
{

void WritePng(const std::string& path, const std::uint8_t* rgba, int width, int height)
{
  const AVCodec* png = avcodec_find_encoder(AV_CODEC_ID_PNG);
  AVCodecContext* context = png ? avcodec_alloc_context3(png) : nullptr;
  if (!context)
  {
    throw std::runtime_error("libavcodec has no PNG encoder");
  }
  context->width = width;
  context->height = height;
  context->pix_fmt = AV_PIX_FMT_RGBA;
  context->time_base = AVRational{ 1, 1 };
  AVPacket* packet = av_packet_alloc();
  int status = avcodec_open2(context, png, nullptr);
  if (status >= 0)
  {
    VideoFrame frame = WrapRgba(const_cast<std::uint8_t*>(rgba), width, height, width * 4);
    status = avcodec_send_frame(context, frame.get());
  }
  if (status >= 0)
  {
    status = avcodec_receive_packet(context, packet);
  }
  if (status >= 0)
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(packet->data), packet->size);
    if (!out)
    {
      status = AVERROR(EIO);
    }
  }
  av_packet_free(&packet);
  avcodec_free_context(&context);
  if (status < 0)
  {
    throw std::runtime_error("cannot write " + path + ": " + LibavErrorText(status));
  }
}

} // namespace raysuite::video
