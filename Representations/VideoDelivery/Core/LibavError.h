#pragma once
// libavutil error codes as text, and the log level RaySuite sets once.
#include <string>

namespace raysuite::video
{

/// av_strerror as a std::string.
std::string LibavErrorText(int status);

/// Quiets libav's per-frame info lines (x264 statistics) once per process,
/// unless RAYSUITE_VIDEO_LOG is set.
void QuietLibavLogOnce();

} // namespace raysuite::video
