#pragma once
// Picture quality of decoded against source frames: SSIM (Wang et al. 2004,
// 11x11 Gaussian window, sigma 1.5, on BT.601 luma) and PSNR over RGB.
#include <cstdint>

namespace raysuite::video
{

/// Mean SSIM of two packed RGBA pictures of the same size (alpha ignored).
double Ssim(const std::uint8_t* a, const std::uint8_t* b, int width, int height, int rowStride);

/// PSNR in dB over the R, G and B channels; +infinity for equal pictures.
double Psnr(const std::uint8_t* a, const std::uint8_t* b, int width, int height, int rowStride);

} // namespace raysuite::video
