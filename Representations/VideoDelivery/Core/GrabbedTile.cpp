#include "GrabbedTile.h"

#include <chrono>
#include <cstring>

namespace raysuite::video
{

std::int64_t NowNs()
{
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
    std::chrono::steady_clock::now().time_since_epoch())
    .count();
}

bool SamePicture(const AVFrame& a, const AVFrame& b)
{
  if (a.width != b.width || a.height != b.height || a.format != b.format)
  {
    return false;
  }
  for (int plane = 0; plane < 3; ++plane)
  {
    const int width = plane ? (a.width + 1) / 2 : a.width;
    const int height = plane ? (a.height + 1) / 2 : a.height;
    for (int j = 0; j < height; ++j)
    {
      if (std::memcmp(a.data[plane] + static_cast<std::ptrdiff_t>(j) * a.linesize[plane],
            b.data[plane] + static_cast<std::ptrdiff_t>(j) * b.linesize[plane],
            static_cast<std::size_t>(width)) != 0)
      {
        return false;
      }
    }
  }
  return true;
}

} // namespace raysuite::video
