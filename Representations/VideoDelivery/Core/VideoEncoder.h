#pragma once
// One H.264/HEVC stream over libavcodec with low-latency settings on every
// path: no B-frames, no look-ahead, zero delay, slice threads, CBR with a
// VBV of about one frame, an infinite GOP and an IDR on request.
#include "VideoCodec.h"
#include "VideoFrame.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

struct AVCodecContext;
struct AVBufferRef;
struct AVPacket;

namespace raysuite::video
{

struct EncodedFrame
{
  std::vector<std::uint8_t> Data; ///< Annex B access unit
  bool KeyFrame = false;
  std::int64_t Index = 0; ///< running number of this encoder's frames
};

class VideoEncoder
{
public:
  using Warning = std::function<void(const std::string&)>;
  /// Opens the first encoder of EncoderCandidates that works; hardware
  /// encoders that fail to open are reported through `warn` and skipped.
  explicit VideoEncoder(const EncoderSettings& settings, Warning warn = {});
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  const std::string& EncoderName() const { return Name; }
  bool IsHardware() const;
  const EncoderSettings& GetSettings() const { return Settings; }
  /// The software pixel format Encode expects (yuv420p, or nv12 for VAAPI/QSV).
  int InputPixelFormat() const { return InputFormat; }

  /// Encodes one frame of InputPixelFormat(); `idr` forces an IDR picture.
  /// Every input gives one output (zero delay).
  EncodedFrame Encode(const AVFrame& frame, bool idr = false);

private:
  bool Open(const std::string& name, std::string& reason);
  void Close();

  EncoderSettings Settings;
  std::string Name;
  AVCodecContext* Context = nullptr;
  AVBufferRef* Device = nullptr; // VAAPI / QSV device
  AVPacket* Packet = nullptr;
  int InputFormat = -1;
  std::int64_t Count = 0;
};

} // namespace raysuite::video
