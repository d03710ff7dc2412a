// SPDX-License-Identifier: BSD-3-Clause
#include "TransparentBands.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace raysuite::fluid
{

namespace
{
struct Fragment
{
  std::uint32_t Pixel;
  float Depth;
  std::uint8_t RGBA[4];
};

// Bit copies: MPI moves doubles as bytes, no arithmetic touches them.
void Pack(const Fragment& f, double out[2])
{
  std::uint64_t words[2] = { 0, 0 };
  std::uint32_t depth = 0, rgba = 0;
  std::memcpy(&depth, &f.Depth, 4);
  std::memcpy(&rgba, f.RGBA, 4);
  words[0] = std::uint64_t(f.Pixel) | (std::uint64_t(depth) << 32);
  words[1] = rgba;
  std::memcpy(out, words, 16);
}

Fragment Unpack(const double in[2])
{
  std::uint64_t words[2];
  std::memcpy(words, in, 16);
  Fragment f;
  f.Pixel = std::uint32_t(words[0]);
  const std::uint32_t depth = std::uint32_t(words[0] >> 32), rgba = std::uint32_t(words[1]);
  std::memcpy(&f.Depth, &depth, 4);
  std::memcpy(f.RGBA, &rgba, 4);
  return f;
}

Fragment At(const SurfaceImage& image, std::size_t p)
{
  Fragment f;
  f.Pixel = std::uint32_t(p);
  f.Depth = image.Depth[p];
  std::copy_n(&image.RGBA[4 * p], 4, f.RGBA);
  return f;
}

// Premultiplied "over", front to back, of one pixel's fragments sorted by depth.
void BlendPixel(const Fragment* begin, const Fragment* end, SurfaceImage& image)
{
  double c[4] = { 0.0, 0.0, 0.0, 0.0 };
  for (const Fragment* f = begin; f != end; ++f)
  {
    const double w = 1.0 - c[3];
    for (int k = 0; k < 4; ++k)
    {
      c[k] += w * f->RGBA[k] / 255.0;
    }
  }
  const std::size_t p = begin->Pixel;
  for (int k = 0; k < 4; ++k)
  {
    image.RGBA[4 * p + k] = std::uint8_t(std::lround(255.0 * std::clamp(c[k], 0.0, 1.0)));
  }
  image.Depth[p] = begin->Depth;
}
} // namespace

std::array<int, 2> TransparentBands::Rows(int height, int bands, int b)
{
  const long long h = std::max(height, 0), n = std::max(bands, 1);
  return { int(h * b / n), int(h * (b + 1) / n) };
}

std::vector<std::vector<double>> TransparentBands::Split(
  const SurfaceImage& image, int bands, int keep)
{
  std::vector<std::vector<double>> buffers(std::size_t(std::max(bands, 1)));
  for (int b = 0; b < bands; ++b)
  {
    if (b == keep)
    {
      continue;
    }
    const std::array<int, 2> rows = Rows(image.Height, bands, b);
    std::vector<double>& out = buffers[std::size_t(b)];
    for (std::size_t p = std::size_t(rows[0]) * image.Width; p < std::size_t(rows[1]) * image.Width;
         ++p)
    {
      if (image.RGBA[4 * p + 3] > 0)
      {
        out.resize(out.size() + FragmentSize);
        Pack(At(image, p), &out[out.size() - FragmentSize]);
      }
    }
  }
  return buffers;
}

void TransparentBands::Blend(
  SurfaceImage& image, int bands, int band, const double* fragments, std::size_t count)
{
  const std::array<int, 2> rows = Rows(image.Height, bands, band);
  const std::size_t begin = std::size_t(rows[0]) * image.Width,
                    end = std::size_t(rows[1]) * image.Width;
  std::vector<Fragment> all;
  all.reserve(count + (end - begin) / 4);
  for (std::size_t p = begin; p < end; ++p)
  {
    if (image.RGBA[4 * p + 3] > 0)
    {
      all.push_back(At(image, p));
    }
  }
  for (std::size_t i = 0; i < count; ++i)
  {
    all.push_back(Unpack(fragments + FragmentSize * i));
  }
  std::sort(all.begin(), all.end(),
    [](const Fragment& a, const Fragment& b)
    { return a.Pixel != b.Pixel ? a.Pixel < b.Pixel : a.Depth < b.Depth; });
  std::fill(image.RGBA.begin(), image.RGBA.end(), std::uint8_t(0));
  std::fill(image.Depth.begin(), image.Depth.end(), 1.0f);
  for (std::size_t i = 0; i < all.size();)
  {
    std::size_t j = i + 1;
    while (j < all.size() && all[j].Pixel == all[i].Pixel)
    {
      ++j;
    }
    if (all[i].Pixel >= begin && all[i].Pixel < end)
    {
      BlendPixel(all.data() + i, all.data() + j, image);
    }
    i = j;
  }
}

} // namespace raysuite::fluid
