// SPDX-License-Identifier: BSD-3-Clause
#include "LayeredDepthCompositor.h"

#include "NormalEncoding.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace raysuite::ctdi
{

LayeredDepthCompositor::LayeredDepthCompositor()
  : Normals(65536)
{
  for (std::uint32_t c = 0; c < Normals.size(); ++c)
    ldi::DecodeNormal(std::uint16_t(c), Normals[c].data());
}

void LayeredDepthCompositor::Composite(const ldi::View& view,
  const std::vector<BranchAppearance>& branches, const ShadingOptions& o,
  std::vector<std::uint8_t>& rgba) const
{
  const std::size_t pixels = std::size_t(view.Cam.Width) * std::size_t(view.Cam.Height);
  if (view.Counts.size() != pixels)
    throw std::invalid_argument("view counts do not match its size");
  const std::vector<std::uint64_t> offsets = ldi::ComputeOffsets(view.Counts);
  if (offsets.back() != view.BranchIds.size() || view.Normals.size() != view.BranchIds.size())
    throw std::invalid_argument("view fragment arrays do not match its counts");
  rgba.resize(4 * pixels);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pixels, 4096),
    [&](const tbb::blocked_range<std::size_t>& r)
    {
      for (std::size_t p = r.begin(); p != r.end(); ++p)
      {
        float c[3] = { 0, 0, 0 }, a = 0;
        for (std::uint64_t f = offsets[p]; f < offsets[p + 1] && a < 0.996f; ++f)
        {
          const std::uint32_t b = view.BranchIds[f];
          if (b >= branches.size())
            continue;
          const BranchAppearance& look = branches[b];
          float alpha = look.Opacity;
          if (alpha <= 0)
            continue;
          const auto& n = Normals[view.Normals[f]];
          const float facing = std::min(1.f, std::abs(n[2])); // headlight: light = view = +z
          if (o.ViewDependentTransparency && alpha < 1)
            alpha = 1 - std::pow(1 - alpha, 1 / std::max(facing, 0.05f));
          const float light = o.Ambient + o.Diffuse * facing;
          const float spec = o.Specular * std::pow(facing, o.SpecularPower);
          const float w = (1 - a) * alpha;
          for (int k = 0; k < 3; ++k)
            c[k] += w * std::min(1.f, look.Color[k] * light + spec);
          a += w;
        }
        // Over the background.
        for (int k = 0; k < 3; ++k)
          c[k] += (1 - a) * o.Background[3] * o.Background[k];
        a += (1 - a) * o.Background[3];
        for (int k = 0; k < 3; ++k)
          rgba[4 * p + k] =
            std::uint8_t(std::lround(255.f * std::clamp(a > 0 ? c[k] / a : 0.f, 0.f, 1.f)));
        rgba[4 * p + 3] = std::uint8_t(std::lround(255.f * std::clamp(a, 0.f, 1.f)));
      }
    });
}

void LayeredDepthCompositor::OverrideColors(const std::vector<ldi::Branch>& branches,
  const std::vector<BranchColor>& chosen, std::vector<BranchAppearance>& looks)
{
  for (std::size_t b = 0; b < branches.size() && b < looks.size(); ++b)
    for (const BranchColor& c : chosen) // a handful: a user's picks
      if (c.Id == branches[b].Id)
        std::copy(c.Color, c.Color + 3, looks[b].Color);
}

std::vector<BranchAppearance> LayeredDepthCompositor::ColorByValue(
  const std::vector<ldi::Branch>& branches, BranchColorMap map, float opacity)
{
  std::vector<BranchAppearance> looks(branches.size());
  if (branches.empty())
    return looks;
  double lo = INFINITY, hi = -INFINITY;
  std::vector<double> mean(branches.size());
  for (std::size_t b = 0; b < branches.size(); ++b)
  {
    mean[b] = 0.5 * (branches[b].SaddleValue + branches[b].ExtremumValue);
    lo = std::min(lo, mean[b]);
    hi = std::max(hi, mean[b]);
  }
  for (std::size_t b = 0; b < branches.size(); ++b)
  {
    const float t = hi > lo ? float((mean[b] - lo) / (hi - lo)) : 0.5f;
    float* c = looks[b].Color;
    if (map == BranchColorMap::HSV)
    {
      // Hue from blue (low) to red (high), full saturation and value.
      const float h = (1 - t) * 4.f; // 0..4 of the six hue sextants
      const int i = std::min(3, int(h));
      const float f = h - float(i);
      const float rgb[5][3] = { { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 1, 1 }, { 0, 0, 1 } };
      for (int k = 0; k < 3; ++k)
        c[k] = rgb[i][k] + f * (rgb[i + 1][k] - rgb[i][k]);
    }
    else
    {
      // Cool to warm through light grey, piecewise linear in RGB between
      // Moreland's end points and midpoint.
      const float cool[3] = { 0.230f, 0.299f, 0.754f }, mid[3] = { 0.865f, 0.865f, 0.865f },
                  warm[3] = { 0.706f, 0.016f, 0.150f };
      for (int k = 0; k < 3; ++k)
        c[k] = t < 0.5f ? cool[k] + 2 * t * (mid[k] - cool[k])
                        : mid[k] + (2 * t - 1) * (warm[k] - mid[k]);
    }
    looks[b].Opacity = opacity;
  }
  return looks;
}

} // namespace raysuite::ctdi
