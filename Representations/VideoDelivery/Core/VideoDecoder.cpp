#include "VideoDecoder.h"

#include "EncoderSelection.h"
#include "LibavError.h"
#include "PixelConverter.h"

#include <algorithm>
#include <stdexcept>
#include <thread>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavutil/pixfmt.h>
}

namespace raysuite::video {

VideoDecoder::VideoDecoder(Codec codec, const std::string& decoder, Warning warn, int threads)
  : Codec_(codec), Threads_(threads) {
  QuietLibavLogOnce();
  Packet_ = av_packet_alloc();
  if (!Packet_) {
    throw std::bad_alloc();
  }
  auto candidates = decoder.empty() ? DecoderCandidates(codec) : std::vector<std::string>{decoder};
  try {
    Name_ = SelectFirstThatOpens(candidates,
      [this](const std::string& name, std::string& reason) { return Open(name, reason); },
      [&warn](const std::string& name, const std::string& reason) {
        if (warn) {
          warn("video decoder " + name + " did not open (" + reason + "), trying the next one");
        }
      });
  } catch (...) {
    av_packet_free(&Packet_);
    throw;
  }
}

VideoDecoder::~VideoDecoder() {
  avcodec_free_context(&Context_);
  av_packet_free(&Packet_);
}

bool VideoDecoder::Open(const std::string& name, std::string& reason) {
  const AVCodec* codec = avcodec_find_decoder_by_name(name.c_str());
  if (!codec) {
    reason = "not compiled in";
    return false;
  }
  avcodec_free_context(&Context_);
  Context_ = avcodec_alloc_context3(codec);
  if (!Context_) {
    throw std::bad_alloc();
  }
  // Slice threads only: frame threads would hold frames back.
  Context_->thread_type = FF_THREAD_SLICE;
  Context_->thread_count = Threads_ > 0 ? Threads_ : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  Context_->flags |= AV_CODEC_FLAG_LOW_DELAY;
  int status = avcodec_open2(Context_, codec, nullptr);
  if (status < 0) {
    reason = LibavErrorText(status);
    avcodec_free_context(&Context_);
    return false;
  }
  return true;
}

void VideoDecoder::LimitPixels(std::int64_t pixels) { Context_->max_pixels = pixels; }

VideoFrame VideoDecoder::Decode(const std::uint8_t* data, std::size_t size) {
  av_packet_unref(Packet_);
  if (av_new_packet(Packet_, static_cast<int>(size)) < 0) {
    throw std::bad_alloc();
  }
  std::copy(data, data + size, Packet_->data);
  int status = avcodec_send_packet(Context_, Packet_);
  if (status < 0 && status != AVERROR(EAGAIN)) {
    throw std::runtime_error(Name_ + " cannot decode this access unit: " + LibavErrorText(status));
  }
  VideoFrame picture(av_frame_alloc());
  VideoFrame last;
  while ((status = avcodec_receive_frame(Context_, picture.get())) >= 0) {
    last = std::move(picture);
    picture.reset(av_frame_alloc());
  }
  if (status != AVERROR(EAGAIN) && status != AVERROR_EOF) {
    throw std::runtime_error(Name_ + " failed: " + LibavErrorText(status));
  }
  return last;
}

void VideoDecoder::ToRgba(const AVFrame& picture, std::uint8_t* rgba, int rowStride) {
  if (!ToRgba_ || ToRgba_->Width() != picture.width || ToRgba_->Height() != picture.height ||
      ToRgba_->SourceFormat() != picture.format) {
    ToRgba_ = std::make_unique<PixelConverter>(picture.width, picture.height, picture.format, AV_PIX_FMT_RGBA, Threads_);
  }
  VideoFrame target = WrapRgba(rgba, picture.width, picture.height, rowStride);
  ToRgba_->Convert(picture, *target);
}

}  // namespace raysuite::video
