// SPDX-License-Identifier: BSD-3-Clause
#include "TileImage.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define RAYSUITE_X86 1
#endif

namespace raysuite::tv
{

void TileImage::OverPixelsScalar(float* rgba, float* depth, const float* behindRgba,
  const float* behindDepth, std::size_t begin, std::size_t end)
{
  for (std::size_t p = begin; p < end; ++p)
  {
    const float t = 1.f - rgba[4 * p + 3];
    for (int c = 0; c < 4; ++c)
      rgba[4 * p + c] += t * behindRgba[4 * p + c];
    if (!(depth[p] < std::numeric_limits<float>::infinity()))
      depth[p] = behindDepth[p];
  }
}

#ifdef RAYSUITE_X86
namespace
{
// Two premultiplied RGBA pixels per 256-bit register: colour += (1 - alpha) x behind.
__attribute__((target("avx2,fma"))) void OverAvx2(
  float* rgba, const float* behind, std::size_t pixels)
{
  const __m256 one = _mm256_set1_ps(1.f);
  std::size_t p = 0;
  for (; p + 2 <= pixels; p += 2)
  {
    const __m256 front = _mm256_loadu_ps(rgba + 4 * p);
    const __m256 back = _mm256_loadu_ps(behind + 4 * p);
    // Broadcast each pixel's alpha (lane 3 of each half) over its four lanes.
    const __m256 alpha = _mm256_permute_ps(front, _MM_SHUFFLE(3, 3, 3, 3));
    _mm256_storeu_ps(rgba + 4 * p, _mm256_fmadd_ps(_mm256_sub_ps(one, alpha), back, front));
  }
}
} // namespace
#endif

bool TileImage::HasAvx2()
{
#ifdef RAYSUITE_X86
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return avx2;
#else
  return false;
#endif
}

void TileImage::OverPixels(
  float* rgba, float* depth, const float* behindRgba, const float* behindDepth, std::size_t n)
{
#ifdef RAYSUITE_X86
  if (HasAvx2())
  {
    OverAvx2(rgba, behindRgba, n);
    // The last odd pixel's colour, and every depth.
    OverPixelsScalar(rgba, depth, behindRgba, behindDepth, n - n % 2, n);
    for (std::size_t p = 0; p < n - n % 2; ++p)
      if (!(depth[p] < std::numeric_limits<float>::infinity()))
        depth[p] = behindDepth[p];
    return;
  }
#endif
  OverPixelsScalar(rgba, depth, behindRgba, behindDepth, 0, n);
}

void TileImage::Grow(int x0, int y0, int w, int h)
{
  if (Width == 0 || Height == 0)
  {
    Reset(x0, y0, w, h); // nothing here yet: where it lies does not count
    return;
  }
  const int nx0 = std::min(X0, x0), ny0 = std::min(Y0, y0);
  const int nx1 = std::max(X0 + Width, x0 + w), ny1 = std::max(Y0 + Height, y0 + h);
  TileImage grown;
  grown.Reset(nx0, ny0, nx1 - nx0, ny1 - ny0);
  for (int y = 0; y < Height; ++y)
  {
    const std::size_t from = std::size_t(y) * std::size_t(Width);
    const std::size_t to =
      std::size_t(Y0 + y - ny0) * std::size_t(grown.Width) + std::size_t(X0 - nx0);
    std::copy_n(&Rgba[4 * from], 4 * std::size_t(Width), &grown.Rgba[4 * to]);
    std::copy_n(&Depth[from], std::size_t(Width), &grown.Depth[to]);
  }
  X0 = grown.X0, Y0 = grown.Y0, Width = grown.Width, Height = grown.Height;
  Rgba.swap(grown.Rgba);
  Depth.swap(grown.Depth);
}

void TileImage::Over(const TileImage& behind)
{
  if (behind.Width == 0 || behind.Height == 0)
    return;
  if (behind.X0 < X0 || behind.Y0 < Y0 || behind.X0 + behind.Width > X0 + Width ||
    behind.Y0 + behind.Height > Y0 + Height)
    Grow(behind.X0, behind.Y0, behind.Width, behind.Height);
  for (int y = 0; y < behind.Height; ++y)
  {
    const std::size_t from = std::size_t(y) * std::size_t(behind.Width);
    const std::size_t to =
      std::size_t(behind.Y0 + y - Y0) * std::size_t(Width) + std::size_t(behind.X0 - X0);
    OverPixels(&Rgba[4 * to], &Depth[to], &behind.Rgba[4 * from], &behind.Depth[from],
      std::size_t(behind.Width));
  }
}

} // namespace raysuite::tv
