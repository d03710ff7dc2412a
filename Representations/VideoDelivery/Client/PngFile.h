#pragma once
// Writes packed RGBA as PNG through libavcodec's PNG encoder.
#include <cstdint>
#include <string>

namespace raysuite::video
{

void WritePng(const std::string& path, const std::uint8_t* rgba, int width, int height);

} // namespace raysuite::video
