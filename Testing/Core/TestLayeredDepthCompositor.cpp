// SPDX-License-Identifier: BSD-3-Clause
// LayeredDepthCompositor (issue 22): translucent fragments against the
// front-to-back result computed by hand, and against a brute-force
// reference per pixel (sort the fragments by depth, then blend back to
// front with the "over" operator from the background up), with negative
// controls that the same tolerance rejects.
#include "LayeredDepthCompositor.h"
#include "NormalEncoding.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>
#include <vector>

using namespace raysuite::ctdi;
namespace ldi = raysuite::ldi;

namespace
{
struct Fragment
{
  float Depth;
  std::uint32_t Branch;
  std::uint16_t Normal;
};

/// A view of width x height pixels from per-pixel fragment lists, stored
/// front to back as the format requires.
ldi::View MakeView(int width, int height, std::vector<std::vector<Fragment>> pixels)
{
  ldi::View v{};
  v.Cam.Width = width, v.Cam.Height = height;
  for (auto& list : pixels)
  {
    std::sort(list.begin(), list.end(),
      [](const Fragment& a, const Fragment& b) { return a.Depth < b.Depth; });
    v.Counts.push_back(std::uint32_t(list.size()));
    for (const Fragment& f : list)
      v.Depth.push_back(f.Depth), v.BranchIds.push_back(f.Branch), v.Normals.push_back(f.Normal);
  }
  return v;
}

std::uint16_t Facing(float z)
{
  const float s = std::sqrt(std::max(0.f, 1 - z * z));
  const float n[3] = { 0.6f * s, 0.8f * s, z };
  return ldi::EncodeNormal(n);
}

/// Brute force for one pixel: its fragments sorted by depth (from any
/// order), blended back to front, C = c_i a_i + (1 - a_i) C, starting from
/// the background (premultiplied), in double; then to 8 bits.
std::array<int, 4> BruteForce(
  std::vector<Fragment> list, const std::vector<BranchAppearance>& looks, const ShadingOptions& o)
{
  std::sort(list.begin(), list.end(),
    [](const Fragment& a, const Fragment& b) { return a.Depth < b.Depth; });
  double C[3], A = o.Background[3];
  for (int k = 0; k < 3; ++k)
    C[k] = double(o.Background[3]) * o.Background[k];
  for (auto it = list.rbegin(); it != list.rend(); ++it)
  {
    if (it->Branch >= looks.size() || !(looks[it->Branch].Opacity > 0))
      continue; // unknown branch or fully transparent: nothing
    const BranchAppearance& look = looks[it->Branch];
    float n[3];
    ldi::DecodeNormal(it->Normal, n);
    const double facing = std::min(1.0, std::abs(double(n[2]))); // headlight along +z
    double alpha = look.Opacity;
    if (o.ViewDependentTransparency && alpha < 1) // 1 - (1 - a)^(1 / cos theta)
      alpha = 1 - std::pow(1 - alpha, 1 / std::max(facing, 0.05));
    const double light = o.Ambient + o.Diffuse * facing,
                 spec = o.Specular * std::pow(facing, o.SpecularPower);
    for (int k = 0; k < 3; ++k)
      C[k] = alpha * std::min(1.0, look.Color[k] * light + spec) + (1 - alpha) * C[k];
    A = alpha + (1 - alpha) * A;
  }
  std::array<int, 4> out;
  for (int k = 0; k < 3; ++k)
    out[std::size_t(k)] = int(std::lround(255 * std::clamp(A > 0 ? C[k] / A : 0.0, 0.0, 1.0)));
  out[3] = int(std::lround(255 * std::clamp(A, 0.0, 1.0)));
  return out;
}

int MaxDifference(
  const std::vector<std::uint8_t>& rgba, const std::vector<std::array<int, 4>>& expected)
{
  int m = 0;
  for (std::size_t p = 0; p < expected.size(); ++p)
    for (int k = 0; k < 4; ++k)
      m = std::max(m, std::abs(int(rgba[4 * p + std::size_t(k)]) - expected[p][std::size_t(k)]));
  return m;
}
} // namespace

TEST(LayeredDepthCompositor, ThreeTranslucentFragmentsByHand)
{
  // Red, green and blue at opacity 1/2, facing the camera (n = +z: light =
  // 0.25 + 0.7 = 0.95, specular 0.25), no view-dependent transparency,
  // transparent background. Shaded colours min(1, c 0.95 + 0.25): red
  // (1, .25, .25), green (.25, 1, .25), blue (.25, .25, 1). Front to back:
  //   after red:   C = .5 (1, .25, .25),          A = .5
  //   after green: C += .25 (.25, 1, .25)  -> (.5625, .375, .1875), A = .75
  //   after blue:  C += .125 (.25, .25, 1) -> (.59375, .40625, .3125), A = .875
  // stored un-premultiplied: C / A = (.678571, .464286, .357143), A.
  const float z[3] = { 0, 0, 1 };
  const std::uint16_t front = ldi::EncodeNormal(z);
  std::vector<BranchAppearance> looks(3);
  for (int b = 0; b < 3; ++b)
  {
    looks[std::size_t(b)].Color[0] = b == 0, looks[std::size_t(b)].Color[1] = b == 1,
    looks[std::size_t(b)].Color[2] = b == 2;
    looks[std::size_t(b)].Opacity = 0.5f;
  }
  ShadingOptions o;
  o.ViewDependentTransparency = false;
  // Pixel 0: two fragments (red over green); pixel 1: all three, stored in
  // the order blue, red, green by depth... given out of order to MakeView,
  // which sorts like the writer.
  const ldi::View view = MakeView(2, 1,
    { { { 1.0f, 0, front }, { 2.0f, 1, front } },
      { { 3.0f, 2, front }, { 1.0f, 0, front }, { 2.0f, 1, front } } });
  std::vector<std::uint8_t> rgba;
  LayeredDepthCompositor().Composite(view, looks, o, rgba);
  auto byte = [](double v) { return int(std::lround(255 * v)); };
  const int two[4] = { byte(0.75), byte(0.5), byte(0.25),
    byte(0.75) }; // (.5625, .375, .1875) / .75
  const int three[4] = { byte(0.59375 / 0.875), byte(0.40625 / 0.875), byte(0.3125 / 0.875),
    byte(0.875) };
  // Within one byte: green's .5 is 127.5, which the float sums round down.
  for (int k = 0; k < 4; ++k)
  {
    EXPECT_NEAR(rgba[std::size_t(k)], two[k], 1) << "two fragments, channel " << k;
    EXPECT_NEAR(rgba[std::size_t(4 + k)], three[k], 1) << "three fragments, channel " << k;
  }
  // Negative control: the other order (green over red) is another picture.
  const ldi::View swapped = MakeView(1, 1, { { { 2.0f, 0, front }, { 1.0f, 1, front } } });
  LayeredDepthCompositor().Composite(swapped, looks, o, rgba);
  EXPECT_GT(std::abs(int(rgba[0]) - two[0]), 40);
}

TEST(LayeredDepthCompositor, MatchesPerPixelSortAndBlend)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  std::uniform_int_distribution<int> count(0, 5), branch(0, 7);
  const int w = 37, h = 23;
  // 7 branches of random colour and opacity (one opaque, one invisible),
  // and fragments of branch 7, which the view does not have.
  std::vector<BranchAppearance> looks(7);
  for (auto& l : looks)
    l.Color[0] = u(rng), l.Color[1] = u(rng), l.Color[2] = u(rng), l.Opacity = 0.1f + 0.6f * u(rng);
  looks[2].Opacity = 1.f;
  looks[5].Opacity = 0.f;
  std::vector<std::vector<Fragment>> pixels(std::size_t(w * h));
  for (auto& list : pixels)
  {
    const int n = count(rng);
    for (int i = 0; i < n; ++i)
      list.push_back({ 1 + 10 * u(rng), std::uint32_t(branch(rng)), Facing(0.1f + 0.9f * u(rng)) });
  }
  int worst = 0;
  for (const bool viewDependent : { false, true })
    for (const float backgroundAlpha : { 0.f, 1.f })
    {
      ShadingOptions o;
      o.ViewDependentTransparency = viewDependent;
      o.Background = { 0.2f, 0.3f, 0.4f, backgroundAlpha };
      std::vector<std::array<int, 4>> expected;
      for (const auto& list : pixels)
        expected.push_back(BruteForce(list, looks, o));
      std::vector<std::uint8_t> rgba;
      LayeredDepthCompositor().Composite(MakeView(w, h, pixels), looks, o, rgba);
      const int error = MaxDifference(rgba, expected);
      worst = std::max(worst, error);
      // Measured 1 (of 255): float against double rounding to the nearest
      // byte, and the compositor's stop at opacity 0.996 (0.004 of the rest).
      EXPECT_LE(error, 1) << (viewDependent ? "view-dependent " : "") << "background alpha "
                          << backgroundAlpha;

      // Negative controls at the same tolerance: fragments blended back to
      // front as stored (order reversed), and one branch's opacity ignored.
      std::vector<std::vector<Fragment>> reversed = pixels;
      for (auto& list : reversed)
      {
        std::sort(list.begin(), list.end(),
          [](const Fragment& a, const Fragment& b) { return a.Depth < b.Depth; });
        for (std::size_t i = 0; i < list.size(); ++i)
          list[i].Depth = -list[i].Depth; // the back fragment first
      }
      LayeredDepthCompositor().Composite(MakeView(w, h, reversed), looks, o, rgba);
      const int wrongOrder = MaxDifference(rgba, expected);
      EXPECT_GT(wrongOrder, 20) << "fragments in the wrong order";
      std::vector<BranchAppearance> opaque = looks;
      opaque[0].Opacity = 1.f;
      LayeredDepthCompositor().Composite(MakeView(w, h, pixels), opaque, o, rgba);
      const int wrongOpacity = MaxDifference(rgba, expected);
      EXPECT_GT(wrongOpacity, 20) << "branch 0 opaque";
      std::printf("negative controls: wrong order %d, branch 0 opaque %d (of 255)\n", wrongOrder,
        wrongOpacity);
    }
  std::printf("compositor against per-pixel sort and blend: largest difference %d of 255\n", worst);
}

// Colours chosen by id (the LDI Branches panel's double-click) replace the
// colour map's for those branches only, whatever their position.
TEST(LayeredDepthCompositor, ChosenColorsReplaceOnlyTheirBranches)
{
  std::vector<ldi::Branch> branches(4);
  for (std::size_t b = 0; b < branches.size(); ++b)
  {
    branches[b].Id = std::int64_t(10 * b + 7);
    branches[b].SaddleValue = double(b);
    branches[b].ExtremumValue = double(b) + 1;
  }
  const auto mapped = LayeredDepthCompositor::ColorByValue(branches, BranchColorMap::HSV, 0.5f);
  auto looks = mapped;
  BranchColor chosen;
  chosen.Id = 27; // the third branch
  chosen.Color[0] = 0.1f, chosen.Color[1] = 0.2f, chosen.Color[2] = 0.3f;
  BranchColor absent;
  absent.Id = 99;
  LayeredDepthCompositor::OverrideColors(branches, { chosen, absent }, looks);
  for (std::size_t b = 0; b < branches.size(); ++b)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(looks[b].Color[k], b == 2 ? chosen.Color[k] : mapped[b].Color[k]) << "branch " << b;
  EXPECT_EQ(looks[2].Opacity, mapped[2].Opacity) << "a colour changes no opacity";
}
