#include "ImageQuality.h"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace raysuite::video
{
namespace
{

constexpr int Radius = 5; // 11 taps

std::array<double, 2 * Radius + 1> GaussianWindow()
{
  std::array<double, 2 * Radius + 1> w{};
  double sum = 0;
  for (int i = -Radius; i <= Radius; ++i)
  {
    w[i + Radius] = std::exp(-(i * i) / (2.0 * 1.5 * 1.5));
    sum += w[i + Radius];
  }
  for (double& v : w)
  {
    v /= sum;
  }
  return w;
}

std::vector<float> Luma(const std::uint8_t* rgba, int width, int height, int rowStride)
{
  std::vector<float> y(static_cast<std::size_t>(width) * height);
  for (int j = 0; j < height; ++j)
  {
    const std::uint8_t* row = rgba + static_cast<std::size_t>(j) * rowStride;
    for (int i = 0; i < width; ++i)
    {
      y[static_cast<std::size_t>(j) * width + i] =
        0.299f * row[4 * i] + 0.587f * row[4 * i + 1] + 0.114f * row[4 * i + 2];
    }
  }
  return y;
}

// Separable blur of one map, "valid" region only (as the reference SSIM).
std::vector<float> Blur(const std::vector<float>& in, int width, int height)
{
  static const auto w = GaussianWindow();
  const int ow = width - 2 * Radius;
  const int oh = height - 2 * Radius;
  std::vector<float> rows(static_cast<std::size_t>(ow) * height);
  for (int j = 0; j < height; ++j)
  {
    const float* src = in.data() + static_cast<std::size_t>(j) * width;
    for (int i = 0; i < ow; ++i)
    {
      double s = 0;
      for (int k = 0; k <= 2 * Radius; ++k)
      {
        s += w[k] * src[i + k];
      }
      rows[static_cast<std::size_t>(j) * ow + i] = static_cast<float>(s);
    }
  }
  std::vector<float> out(static_cast<std::size_t>(ow) * oh);
  for (int j = 0; j < oh; ++j)
  {
    for (int i = 0; i < ow; ++i)
    {
      double s = 0;
      for (int k = 0; k <= 2 * Radius; ++k)
      {
        s += w[k] * rows[static_cast<std::size_t>(j + k) * ow + i];
      }
      out[static_cast<std::size_t>(j) * ow + i] = static_cast<float>(s);
    }
  }
  return out;
}

} // namespace

double Ssim(const std::uint8_t* a, const std::uint8_t* b, int width, int height, int rowStride)
{
  if (width <= 2 * Radius || height <= 2 * Radius)
  {
    throw std::invalid_argument("SSIM needs pictures larger than its 11x11 window");
  }
  const std::vector<float> x = Luma(a, width, height, rowStride);
  const std::vector<float> y = Luma(b, width, height, rowStride);
  std::vector<float> xx(x.size()), yy(x.size()), xy(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
  {
    xx[i] = x[i] * x[i];
    yy[i] = y[i] * y[i];
    xy[i] = x[i] * y[i];
  }
  const auto mx = Blur(x, width, height), my = Blur(y, width, height);
  const auto sxx = Blur(xx, width, height), syy = Blur(yy, width, height),
             sxy = Blur(xy, width, height);
  constexpr double c1 = (0.01 * 255) * (0.01 * 255);
  constexpr double c2 = (0.03 * 255) * (0.03 * 255);
  double sum = 0;
  for (std::size_t i = 0; i < mx.size(); ++i)
  {
    const double ux = mx[i], uy = my[i];
    const double vx = sxx[i] - ux * ux, vy = syy[i] - uy * uy, cxy = sxy[i] - ux * uy;
    sum += ((2 * ux * uy + c1) * (2 * cxy + c2)) / ((ux * ux + uy * uy + c1) * (vx + vy + c2));
  }
  return sum / static_cast<double>(mx.size());
}

double Psnr(const std::uint8_t* a, const std::uint8_t* b, int width, int height, int rowStride)
{
  double squared = 0;
  for (int j = 0; j < height; ++j)
  {
    const std::uint8_t* ra = a + static_cast<std::size_t>(j) * rowStride;
    const std::uint8_t* rb = b + static_cast<std::size_t>(j) * rowStride;
    for (int i = 0; i < width; ++i)
    {
      for (int c = 0; c < 3; ++c)
      {
        const double d = static_cast<double>(ra[4 * i + c]) - rb[4 * i + c];
        squared += d * d;
      }
    }
  }
  if (squared == 0)
  {
    return std::numeric_limits<double>::infinity();
  }
  const double mse = squared / (3.0 * width * height);
  return 10.0 * std::log10(255.0 * 255.0 / mse);
}

} // namespace raysuite::video
