// SPDX-License-Identifier: BSD-3-Clause
// raysuite_image_quality A.rgba B.rgba WIDTH HEIGHT: prints "ssim psnr" of
// two raw RGBA pictures with raysuite::video::Ssim and Psnr, so that
// Testing/Tools/test_ssim_reference.py can hold the Python SSIM of
// compare_images.py against the C++ one on the same pictures.
#include "ImageQuality.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

using raysuite::video::Psnr;
using raysuite::video::Ssim;

int main(int argc, char** argv)
{
  if (argc != 5)
  {
    std::fprintf(stderr, "usage: %s A.rgba B.rgba WIDTH HEIGHT\n", argv[0]);
    return 2;
  }
  const int w = std::atoi(argv[3]), h = std::atoi(argv[4]);
  std::vector<std::uint8_t> pictures[2];
  for (int k = 0; k < 2; ++k)
  {
    FILE* f = std::fopen(argv[1 + k], "rb");
    if (!f)
      return 2;
    pictures[k].resize(std::size_t(4 * w * h));
    const std::size_t got = std::fread(pictures[k].data(), 1, pictures[k].size(), f);
    std::fclose(f);
    if (got != pictures[k].size())
      return 2;
  }
  std::printf("%.10f %.10f\n", Ssim(pictures[0].data(), pictures[1].data(), w, h, w * 4),
    Psnr(pictures[0].data(), pictures[1].data(), w, h, w * 4));
  return 0;
}
