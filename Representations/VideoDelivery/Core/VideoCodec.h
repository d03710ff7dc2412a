#pragma once
// Codec names and the encoder settings every RaySuite video path shares.
#include <cstdint>
#include <string>

namespace raysuite::video
{

enum class Codec : std::uint8_t
{
  H264 = 0,
  HEVC = 1
};

/// "h264" or "hevc".
const char* CodecName(Codec codec);
/// Parses "h264"/"avc" or "hevc"/"h265" (any case); throws std::invalid_argument.
Codec ParseCodec(const std::string& name);

/// What a stream is encoded with. The defaults are the low-latency ones the
/// thesis (6.5) and every remote-visualization peer use.
struct EncoderSettings
{
  video::Codec Codec = video::Codec::H264;
  int Width = 0;
  int Height = 0;
  /// Target of the constant-bitrate rate control, bits per second.
  std::int64_t BitRate = 16'000'000;
  /// Nominal frame rate: the VBV holds one frame at this rate.
  int FrameRate = 60;
  /// Software encoder preset (x264/x265 names; NVENC maps it to p1..p7).
  std::string Preset = "ultrafast";
  /// Encoder threads (slice threads); 0 = one per core.
  int Threads = 0;
  /// Encoder by FFmpeg name ("libx264", "h264_nvenc", ...); empty = the first
  /// that opens in the order of EncoderCandidates. RAYSUITE_VIDEO_ENCODER
  /// overrides an empty value.
  std::string Encoder;
  /// Converter threads for RGBA -> YUV; 0 = one per core.
  int ConversionThreads = 0;
};

} // namespace raysuite::video
