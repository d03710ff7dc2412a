#pragma once
// H.264/HEVC decoding over libavcodec to packed RGBA: NVDEC (cuvid) when a
// device is there, FFmpeg's own decoder otherwise. No frame is held back.
#include "VideoCodec.h"
#include "VideoFrame.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

struct AVCodecContext;
struct AVPacket;

namespace raysuite::video
{

class PixelConverter;

class VideoDecoder
{
public:
  using Warning = std::function<void(const std::string&)>;
  /// `decoder` empty: the first of DecoderCandidates that opens.
  explicit VideoDecoder(
    video::Codec codec, const std::string& decoder = {}, Warning warn = {}, int threads = 0);
  ~VideoDecoder();
  VideoDecoder(const VideoDecoder&) = delete;
  VideoDecoder& operator=(const VideoDecoder&) = delete;

  const std::string& DecoderName() const { return Name; }
  /// Pictures larger than this (as the bitstream announces them) fail to
  /// decode instead of being allocated.
  void LimitPixels(std::int64_t pixels);

  /// Decodes one access unit. Returns the decoded picture (YUV, decoder
  /// memory) or null when the unit gave none (e.g. data before the first IDR).
  /// Throws on corrupt data.
  VideoFrame Decode(const std::uint8_t* data, std::size_t size);

  /// Converts a decoded picture to packed RGBA (rowStride bytes per row).
  void ToRgba(const AVFrame& picture, std::uint8_t* rgba, int rowStride);

private:
  bool Open(const std::string& name, std::string& reason);

  video::Codec Codec;
  int Threads;
  std::string Name;
  AVCodecContext* Context = nullptr;
  AVPacket* Packet = nullptr;
  std::unique_ptr<PixelConverter> RgbaConverter;
};

} // namespace raysuite::video
