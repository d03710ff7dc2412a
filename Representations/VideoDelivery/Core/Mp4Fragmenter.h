#pragma once
// Wraps an Annex B stream into fragmented MP4 for the browser's Media Source
// Extensions fallback, through libavformat's mp4 muxer with
// empty_moov+default_base_moof+frag_every_frame (frag_keyframe would stall
// on an infinite GOP), flushed after every frame so none waits for the next.
#include "VideoCodec.h"
#include "VideoEncoder.h"

#include <cstdint>
#include <vector>

struct AVFormatContext;
struct AVIOContext;

namespace raysuite::video
{

class Mp4Fragmenter
{
public:
  explicit Mp4Fragmenter(const EncoderSettings& stream);
  ~Mp4Fragmenter();
  Mp4Fragmenter(const Mp4Fragmenter&) = delete;
  Mp4Fragmenter& operator=(const Mp4Fragmenter&) = delete;

  /// The bytes to append to the browser's SourceBuffer for this frame: the
  /// initialisation segment (ftyp + moov) before the first fragment, which
  /// must be a key frame, then one moof + mdat per frame.
  std::vector<std::uint8_t> Wrap(const EncodedFrame& frame);

private:
  void Start(const EncodedFrame& keyFrame);
  static int Collect(void* opaque, std::uint8_t* data, int size);

  EncoderSettings Stream;
  AVFormatContext* Muxer = nullptr;
  AVIOContext* Output = nullptr;
  std::vector<std::uint8_t> Bytes;
  std::int64_t Next = 0;
};

} // namespace raysuite::video
