#include "Premultiplied.h"

#include <algorithm>
#include <cstddef>

namespace raysuite::video
{

void LayOverBackground(
  std::uint8_t* rgba, int width, int height, int rowStride, const double background[3])
{
  int colour[3];
  for (int k = 0; k < 3; ++k)
  {
    colour[k] = static_cast<int>(std::clamp(background[k], 0.0, 1.0) * 255.0 + 0.5);
  }
  for (int j = 0; j < height; ++j)
  {
    std::uint8_t* p = rgba + static_cast<std::size_t>(j) * rowStride;
    for (int i = 0; i < width; ++i, p += 4)
    {
      const int clear = 255 - p[3];
      for (int k = 0; k < 3; ++k)
      {
        p[k] = static_cast<std::uint8_t>(std::min(255, p[k] + (clear * colour[k] + 127) / 255));
      }
      p[3] = 255;
    }
  }
}

} // namespace raysuite::video
