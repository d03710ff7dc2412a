#pragma once
// Which libavcodec encoder a stream uses: hardware first, software last.
#include "VideoCodec.h"

#include <functional>
#include <string>
#include <vector>

namespace raysuite::video
{

/// Encoders to try for a codec, best first: NVENC, VAAPI, QSV, then the
/// software encoder (libx264 / libx265). A non-empty `override` (a settings
/// value or RAYSUITE_VIDEO_ENCODER) is tried first and the software encoder
/// stays as the last resort.
std::vector<std::string> EncoderCandidates(Codec codec, const std::string& override = {});

/// The decoders to try for a codec: NVDEC (cuvid) first, then FFmpeg's own.
std::vector<std::string> DecoderCandidates(Codec codec);

/// Walks the candidates and returns the first one `tryOpen` accepts.
/// `onRefused(name, reason)` is told of each one that was compiled in but did
/// not open (no device, session limit): the caller logs it as a warning.
/// Throws std::runtime_error when none opens.
std::string SelectFirstThatOpens(const std::vector<std::string>& candidates,
  const std::function<bool(const std::string&, std::string& reason)>& tryOpen,
  const std::function<void(const std::string&, const std::string&)>& onRefused);

} // namespace raysuite::video
