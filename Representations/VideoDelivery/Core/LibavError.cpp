#include "LibavError.h"

#include <cstdlib>
#include <mutex>

extern "C"
{
#include <libavutil/error.h>
#include <libavutil/log.h>
}

namespace raysuite::video
{

std::string LibavErrorText(int status)
{
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(status, text, sizeof(text));
  return text;
}

void QuietLibavLogOnce()
{
  static std::once_flag once;
  std::call_once(once,
    []
    {
      if (!std::getenv("RAYSUITE_VIDEO_LOG"))
      {
        av_log_set_level(AV_LOG_ERROR);
      }
    });
}

} // namespace raysuite::video
