#pragma once
// Frames that look like renderings (smooth background, a shaded sphere that
// moves, thin lines) for the video tests, and small helpers.
#include <cmath>
#include <cstdint>
#include <vector>

namespace raysuite::video::testing {

inline std::vector<std::uint8_t> RenderedLikeFrame(int width, int height, int frame) {
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width) * height * 4);
  const double cx = width * (0.3 + 0.02 * frame), cy = height * 0.5, radius = height * 0.3;
  for (int j = 0; j < height; ++j) {
    for (int i = 0; i < width; ++i) {
      double r = 40 + 60.0 * j / height, g = 50 + 50.0 * j / height, b = 80 + 90.0 * j / height;
      const double dx = (i - cx) / radius, dy = (j - cy) / radius, d2 = dx * dx + dy * dy;
      if (d2 < 1) {
        const double shade = 0.2 + 0.8 * std::max(0.0, (-dx - dy + std::sqrt(1 - d2)) / std::sqrt(3.0));
        r = 230 * shade;
        g = 120 * shade;
        b = 40 * shade;
      }
      if ((i + frame) % 97 == 0 || j % 89 == 0) {
        r = g = b = 250;  // grid lines: edges the codec must keep
      }
      std::uint8_t* p = rgba.data() + (static_cast<std::size_t>(j) * width + i) * 4;
      p[0] = static_cast<std::uint8_t>(r);
      p[1] = static_cast<std::uint8_t>(g);
      p[2] = static_cast<std::uint8_t>(b);
      p[3] = 255;
    }
  }
  return rgba;
}

}  // namespace raysuite::video::testing
