#pragma once
// ParaView's server pictures are premultiplied RGBA with a transparent
// background that the client fills; video has no alpha, so the picture is
// laid over the background colour before it is encoded.
#include <cstdint>

namespace raysuite::video
{

/// In place: rgb += (255 - a) * background / 255, then a = 255.
void LayOverBackground(
  std::uint8_t* rgba, int width, int height, int rowStride, const double background[3]);

} // namespace raysuite::video
