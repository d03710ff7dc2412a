// SPDX-License-Identifier: BSD-3-Clause
// raysuite::video::Ssim and Psnr against values computed here from the
// definitions (issue 22), written plainly: SSIM of Wang et al. 2004 per
// 11x11 window with explicit 2-D Gaussian weights (sigma 1.5, normalised),
// means, variances and covariance as weighted sums of deviations (not
// E[x^2] - mu^2), K1 = 0.01, K2 = 0.03, L = 255, on BT.601 luma, averaged
// over the windows that fit in the picture; and by hand on pictures where
// the equations reduce to a number. Also the tool that lets the Python
// implementation be compared with this one (test_ssim_reference.py).
#include "ImageQuality.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

using raysuite::video::Psnr;
using raysuite::video::Ssim;

namespace
{
struct Picture
{
  int W, H;
  std::vector<std::uint8_t> Rgba;
  Picture(int w, int h)
    : W(w)
    , H(h)
    , Rgba(std::size_t(4 * w * h), 255)
  {
  }
  void Set(int x, int y, int r, int g, int b)
  {
    std::uint8_t* p = &Rgba[std::size_t(4 * (y * W + x))];
    p[0] = std::uint8_t(r), p[1] = std::uint8_t(g), p[2] = std::uint8_t(b);
  }
  double Luma(int x, int y) const
  {
    const std::uint8_t* p = &Rgba[std::size_t(4 * (y * W + x))];
    return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
  }
};

double PlainSsim(const Picture& a, const Picture& b)
{
  const int r = 5;
  double g[11], sum = 0;
  for (int i = 0; i < 11; ++i)
    sum += g[i] = std::exp(-double((i - r) * (i - r)) / (2 * 1.5 * 1.5));
  const double c1 = (0.01 * 255) * (0.01 * 255), c2 = (0.03 * 255) * (0.03 * 255);
  double total = 0;
  int windows = 0;
  for (int y0 = 0; y0 + 11 <= a.H; ++y0)
    for (int x0 = 0; x0 + 11 <= a.W; ++x0)
    {
      double mx = 0, my = 0;
      for (int j = 0; j < 11; ++j)
        for (int i = 0; i < 11; ++i)
        {
          const double w = g[i] * g[j] / (sum * sum);
          mx += w * a.Luma(x0 + i, y0 + j), my += w * b.Luma(x0 + i, y0 + j);
        }
      double vx = 0, vy = 0, cxy = 0;
      for (int j = 0; j < 11; ++j)
        for (int i = 0; i < 11; ++i)
        {
          const double w = g[i] * g[j] / (sum * sum);
          const double dx = a.Luma(x0 + i, y0 + j) - mx, dy = b.Luma(x0 + i, y0 + j) - my;
          vx += w * dx * dx, vy += w * dy * dy, cxy += w * dx * dy;
        }
      total += (2 * mx * my + c1) * (2 * cxy + c2) / ((mx * mx + my * my + c1) * (vx + vy + c2));
      ++windows;
    }
  return total / windows;
}

Picture Noise(int w, int h, unsigned seed)
{
  Picture p(w, h);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> u(0, 255);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      p.Set(x, y, u(rng), u(rng), u(rng));
  return p;
}
} // namespace

TEST(ImageQualityReference, ConstantPicturesHaveTheHandComputedSsim)
{
  // Flat grey p against flat grey q: every window has sigma = 0, so
  // SSIM = (2 p q + C1) / (p^2 + q^2 + C1) (the C2 factors cancel).
  // p = 100, q = 120, C1 = 6.5025: 24006.5025 / 24406.5025 = 0.98361...
  Picture a(16, 13), b(16, 13);
  for (int y = 0; y < 13; ++y)
    for (int x = 0; x < 16; ++x)
      a.Set(x, y, 100, 100, 100), b.Set(x, y, 120, 120, 120);
  const double hand = 24006.5025 / 24406.5025;
  EXPECT_NEAR(PlainSsim(a, b), hand, 1e-9);
  // Measured 5.1e-6: the float maps' E[x^2] - mu^2 cancels on flat bright
  // areas (x^2 = 1e4 in float), relative to C2 = 58.5; tolerance 4 times that.
  EXPECT_NEAR(Ssim(a.Rgba.data(), b.Rgba.data(), 16, 13, 16 * 4), hand, 2e-5);
  EXPECT_DOUBLE_EQ(Ssim(a.Rgba.data(), a.Rgba.data(), 16, 13, 16 * 4), 1.0);
  // PSNR by hand: every channel 20 off, MSE 400: 10 log10(255^2 / 400).
  EXPECT_NEAR(Psnr(a.Rgba.data(), b.Rgba.data(), 16, 13, 16 * 4),
    10 * std::log10(255.0 * 255.0 / 400.0), 1e-9);
}

TEST(ImageQualityReference, AnAntiCorrelatedPictureIsNearMinusOne)
{
  // A checkerboard of 80 and 160 against its negative 240 - v: the two
  // are anti-correlated in every window, so SSIM is close to -1 (the
  // structure term (-2 var + C2) / (2 var + C2) with var near 40^2; the
  // luminance term near 1).
  Picture a(12, 12), b(12, 12);
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 12; ++x)
    {
      const int v = ((x + y) % 2) ? 160 : 80;
      a.Set(x, y, v, v, v), b.Set(x, y, 240 - v, 240 - v, 240 - v);
    }
  const double plain = PlainSsim(a, b);
  EXPECT_LT(plain, -0.9); // anti-correlated: close to -1
  EXPECT_NEAR(Ssim(a.Rgba.data(), b.Rgba.data(), 12, 12, 12 * 4), plain, 2e-5);
}

TEST(ImageQualityReference, SsimMatchesThePlainDefinitionOnNoiseAndBlur)
{
  double worst = 0;
  for (const auto& [w, h] : { std::pair<int, int>{ 11, 11 }, { 12, 17 }, { 31, 24 } })
  {
    const Picture a = Noise(w, h, 1);
    Picture b = a, c = Noise(w, h, 2);
    // b: a with a little noise added and a box blur of its green channel.
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> n(-12, 12);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
      {
        std::uint8_t* p = &b.Rgba[std::size_t(4 * (y * w + x))];
        for (int k = 0; k < 3; ++k)
          p[k] = std::uint8_t(std::clamp(int(p[k]) + n(rng), 0, 255));
        if (x > 0)
          p[1] = std::uint8_t((int(p[1]) + int(a.Rgba[std::size_t(4 * (y * w + x - 1) + 1)])) / 2);
      }
    for (const Picture* other : { &b, &c })
    {
      const double plain = PlainSsim(a, *other);
      const double fast = Ssim(a.Rgba.data(), other->Rgba.data(), w, h, w * 4);
      worst = std::max(worst, std::abs(plain - fast));
      // Measured 4.0e-7 here (5.1e-6 on flat pictures, above).
      EXPECT_NEAR(fast, plain, 2e-5) << w << "x" << h;
    }
    // Negative control: the same pair one pixel shifted is a different value.
    Picture shifted = b;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int k = 0; k < 4; ++k)
          shifted.Rgba[std::size_t(4 * (y * w + x) + k)] =
            b.Rgba[std::size_t(4 * (y * w + (x + 1) % w) + k)];
    EXPECT_GT(std::abs(Ssim(a.Rgba.data(), shifted.Rgba.data(), w, h, w * 4) - PlainSsim(a, b)),
      1000 * 2e-5);
  }
  std::printf("SSIM against the plain definition: largest difference %.3g\n", worst);
}
