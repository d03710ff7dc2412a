// SPDX-License-Identifier: BSD-3-Clause
// Format version 2's fragment coding (LdiFragmentCoding.h): residuals
// worked out by hand from the format description for small grids (every
// kind of prediction, branch matching, layer-major order, bands), and
// lossless round trips of random and rendered-like grids: empty pixels,
// many layers, repeated branches, 1x1 and one-row images, both depth code
// widths and both orders, views large enough to be coded on several
// threads.
#include "LdiFragmentCoding.h"
#include "LdiTestData.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

namespace
{
using namespace raysuite::ldi;
namespace ldi = raysuite::ldi;
using coding::FragmentOrder;
using coding::ResidualOrder;

constexpr ResidualOrder Layers{ FragmentOrder::Layer, FragmentOrder::Layer };
constexpr ResidualOrder Pixels{ FragmentOrder::Pixel, FragmentOrder::Pixel };

/// A grid and its codes, in pixel order.
template <typename DepthCode>
struct Codes
{
  std::uint64_t Width = 0, Height = 0;
  std::vector<std::uint32_t> Counts, Ids;
  std::vector<DepthCode> Depth;
  std::vector<std::uint16_t> Normals;

  coding::FragmentGrid Grid() const
  {
    return { this->Counts, this->Ids, this->Width, this->Height };
  }
};

template <typename DepthCode>
void ExpectRoundTrip(const Codes<DepthCode>& codes, ResidualOrder order, const std::string& what)
{
  std::vector<DepthCode> depthResiduals, depth;
  std::vector<std::uint16_t> normalResiduals, normals;
  coding::ToResiduals(
    codes.Grid(), codes.Depth, codes.Normals, order, depthResiduals, normalResiduals);
  ASSERT_EQ(depthResiduals.size(), codes.Depth.size()) << what;
  ASSERT_EQ(normalResiduals.size(), codes.Normals.size()) << what;
  coding::FromResiduals(codes.Grid(), depthResiduals, normalResiduals, order, depth, normals);
  EXPECT_EQ(depth, codes.Depth) << what;
  EXPECT_EQ(normals, codes.Normals) << what;
}

template <typename DepthCode>
void ExpectResiduals(const Codes<DepthCode>& codes, ResidualOrder order,
  const std::vector<DepthCode>& depth, const std::vector<std::uint16_t>& normals)
{
  std::vector<DepthCode> depthResiduals;
  std::vector<std::uint16_t> normalResiduals;
  coding::ToResiduals(
    codes.Grid(), codes.Depth, codes.Normals, order, depthResiduals, normalResiduals);
  EXPECT_EQ(depthResiduals, depth);
  EXPECT_EQ(normalResiduals, normals);
  ExpectRoundTrip(codes, order, "hand-made grid");
}

TEST(LdiFragmentCoding, ZigZag)
{
  EXPECT_EQ(coding::ZigZag<std::uint16_t>(0), 0);
  EXPECT_EQ(coding::ZigZag<std::uint16_t>(std::uint16_t(-1)), 1);
  EXPECT_EQ(coding::ZigZag<std::uint16_t>(1), 2);
  EXPECT_EQ(coding::ZigZag<std::uint16_t>(std::uint16_t(-2)), 3);
  EXPECT_EQ(coding::ZigZag<std::uint16_t>(0x7fff), 0xfffe);
  EXPECT_EQ(coding::ZigZag<std::uint16_t>(0x8000), 0xffff);
  EXPECT_EQ(coding::ZigZag<std::uint8_t>(128), 255);
  EXPECT_EQ(coding::ZigZag<std::uint32_t>(0x80000000u), 0xffffffffu);
  for (std::uint32_t v = 0; v < 65536; ++v)
  {
    const auto u = std::uint16_t(v);
    ASSERT_EQ(coding::UnZigZag(coding::ZigZag(u)), u);
  }
  for (const std::uint32_t v : { 0u, 1u, 12345u, 0x7fffffffu, 0x80000000u, 0xffffffffu })
  {
    EXPECT_EQ(coding::UnZigZag(coding::ZigZag(v)), v);
  }
}

TEST(LdiFragmentCoding, PredictionsByHand)
{
  // 3 x 3 pixels of branch 0, pixel (1, 0) with a second fragment (rank
  // 1): every prediction of the format description once. Worked out in
  // Documentation/LdiBundleFormat.md terms, residual = zig-zag(code - guess):
  //   depth                                      normal x byte (y byte 128)
  //   (0,0) nothing           0      1000 -> 2000   nothing 0      100 -> 200
  //   (1,0) first: left       1000     10 -> 20     left 100        10 -> 20
  //   (1,0) second: in front  1010    390 -> 780    in front 110   -60 -> 119
  //   (2,0) line left 2*1010-1000       1 -> 2      left 110        10 -> 20
  //   (0,1) below             1000      3 -> 6      below 100        4 -> 8
  //   (1,1) plane 1003+1010-1000        1 -> 2      median 110      -2 -> 3
  //   (2,1) plane 1014+1021-1010        1 -> 2      median 118       0 -> 0
  //   (0,2) line below 2*1003-1000      1 -> 2      below 104      -14 -> 27
  //   (1,2) plane 1007+1014-1003       -1 -> 1      median 94        6 -> 12
  //   (2,2) plane 1017+1026-1014        1 -> 2      median 110       9 -> 18
  // The y bytes: 128 (nothing before it) -> 255, the second fragment of
  // (1,0) 10 after 128 in front -> 235, the others 0.
  Codes<std::uint16_t> codes;
  codes.Width = 3;
  codes.Height = 3;
  codes.Counts = { 1, 2, 1, 1, 1, 1, 1, 1, 1 };
  codes.Ids.assign(10, 0);
  codes.Depth = { 1000, 1010, 1400, 1021, 1003, 1014, 1026, 1007, 1017, 1030 };
  const std::uint16_t x[10] = { 100, 110, 50, 120, 104, 108, 118, 90, 100, 119 };
  for (std::size_t i = 0; i < 10; ++i)
  {
    codes.Normals.push_back(std::uint16_t(x[i] | (i == 2 ? 10 : 128) << 8));
  }
  ExpectResiduals(codes, Pixels, { 2000, 20, 780, 2, 6, 2, 2, 2, 1, 2 },
    { 200 | 255 << 8, 20, 119 | 235 << 8, 20, 8, 3, 0, 27, 12, 18 });
  // Layer-major: the first fragment of every pixel, then the second one.
  ExpectResiduals(codes, Layers, { 2000, 20, 2, 6, 2, 2, 2, 1, 2, 780 },
    { 200 | 255 << 8, 20, 20, 8, 3, 0, 27, 12, 18, 119 | 235 << 8 });
}

TEST(LdiFragmentCoding, SurfacesAreMatchedByBranchAndRank)
{
  // Left pixel: branch 1 at depth 500; then branch 0 in front of branch 1.
  // Branch 0's fragment has no match on the left: the left pixel's
  // fragment of the same layer (500) predicts it; branch 1's is matched
  // across layers (k 1 to k 0): 510 - 500.
  Codes<std::uint16_t> codes;
  codes.Width = 2;
  codes.Height = 1;
  codes.Counts = { 1, 2 };
  codes.Ids = { 1, 0, 1 };
  codes.Depth = { 500, 300, 510 };
  codes.Normals = { 0, 0, 0 };
  ExpectResiduals(codes, Pixels, { 1000, 399, 20 }, { 0, 0, 0 });
}

TEST(LdiFragmentCoding, BandsArePredictedOnTheirOwn)
{
  // A column of 70 pixels, depth 1000 + y: along a line from row 2 on,
  // except that row BandRows (64) starts a band and sees no row below.
  Codes<std::uint32_t> codes;
  codes.Width = 1;
  codes.Height = 70;
  codes.Counts.assign(70, 1);
  codes.Ids.assign(70, 3);
  codes.Normals.assign(70, 0);
  std::vector<std::uint32_t> expected(70, 0);
  for (std::uint32_t y = 0; y < 70; ++y)
  {
    codes.Depth.push_back(1000 + y);
  }
  ASSERT_EQ(coding::BandRows, 64u);
  expected[0] = 2000;
  expected[1] = 2;
  expected[64] = 2 * 1064;
  expected[65] = 2;
  ExpectResiduals(codes, Layers, expected, std::vector<std::uint16_t>(70, 0));
}

/// Random counts (many empty pixels, some far over 16 fragments), branch
/// ids from a few (so that branches repeat within pixels), random codes.
template <typename DepthCode>
Codes<DepthCode> RandomCodes(std::uint64_t width, std::uint64_t height, std::uint32_t seed)
{
  std::mt19937 rng(seed);
  Codes<DepthCode> codes;
  codes.Width = width;
  codes.Height = height;
  for (std::uint64_t p = 0; p < width * height; ++p)
  {
    const std::uint32_t kind = rng() % 10;
    const std::uint32_t count = kind < 4 ? 0 : kind < 9 ? 1 + rng() % 6 : 17 + rng() % 60;
    codes.Counts.push_back(count);
    for (std::uint32_t k = 0; k < count; ++k)
    {
      codes.Ids.push_back(rng() % 3 == 0 ? 7 : rng() % 4);
      codes.Depth.push_back(DepthCode(rng()));
      codes.Normals.push_back(std::uint16_t(rng()));
    }
  }
  return codes;
}

template <typename DepthCode>
void RoundTripRandomGrids()
{
  const std::pair<std::uint64_t, std::uint64_t> sizes[] = { { 1, 1 }, { 1, 2 }, { 2, 1 }, { 9, 7 },
    { 1, 150 }, { 150, 1 }, { 31, 140 } };
  std::uint32_t seed = 1;
  for (const auto& [width, height] : sizes)
  {
    const Codes<DepthCode> codes = RandomCodes<DepthCode>(width, height, seed++);
    for (const ResidualOrder order :
      { Layers, Pixels, ResidualOrder{ FragmentOrder::Pixel, FragmentOrder::Layer } })
    {
      ExpectRoundTrip(codes, order,
        std::to_string(width) + " x " + std::to_string(height) + ", depth in " +
          (order.Depth == FragmentOrder::Layer ? "layers" : "pixels"));
    }
  }
}

TEST(LdiFragmentCoding, RandomGridsRoundTrip16)
{
  RoundTripRandomGrids<std::uint16_t>();
}

TEST(LdiFragmentCoding, RandomGridsRoundTrip32)
{
  RoundTripRandomGrids<std::uint32_t>();
}

TEST(LdiFragmentCoding, EmptyAndDeepPixels)
{
  Codes<std::uint16_t> codes;
  codes.Width = 3;
  codes.Height = 2;
  codes.Counts.assign(6, 0);
  ExpectRoundTrip(codes, Layers, "no fragments");
  // One pixel of 70000 fragments of one branch between empty ones, and a
  // deep pixel beside one as deep with other branches.
  codes.Counts = { 0, 70000, 0, 40, 40, 0 };
  for (std::uint32_t k = 0; k < 70000 + 80; ++k)
  {
    codes.Ids.push_back(k < 70000 ? 5 : k % 3);
    codes.Depth.push_back(std::uint16_t(k * 7));
    codes.Normals.push_back(std::uint16_t(k * 13));
  }
  ExpectRoundTrip(codes, Layers, "deep pixels");
}

TEST(LdiFragmentCoding, RenderedViewRoundTripsOnSeveralThreads)
{
  // 256 x 256 pixels of nested spheres: 4 bands and ~290,000 fragments,
  // enough to be coded in parallel where the machine has several cores.
  const View view = ldi::testing::MakeSpheresView(ldi::testing::MakeCamera(256, 256), 6, false, 97);
  Codes<std::uint32_t> codes;
  codes.Width = codes.Height = 256;
  codes.Counts = view.Counts;
  codes.Ids = view.BranchIds;
  codes.Normals = view.Normals;
  codes.Depth.resize(view.Depth.size());
  std::memcpy(codes.Depth.data(), view.Depth.data(), 4 * view.Depth.size());
  ASSERT_GT(codes.Depth.size(), 250000u);
  ExpectRoundTrip(codes, Layers, "spheres");
  ExpectRoundTrip(codes, Pixels, "spheres");
  // Inside the spheres the residuals are small.
  std::vector<std::uint32_t> depth;
  std::vector<std::uint16_t> normals;
  coding::ToResiduals(codes.Grid(), codes.Depth, codes.Normals, Pixels, depth, normals);
  std::size_t small = 0;
  for (const std::uint16_t n : normals)
  {
    small += (n & 0xff) <= 4 && (n >> 8) <= 4;
  }
  EXPECT_GT(small, normals.size() * 8 / 10);
}

TEST(LdiFragmentCoding, InconsistentGridsAreRefused)
{
  Codes<std::uint16_t> codes = RandomCodes<std::uint16_t>(4, 3, 9);
  std::vector<std::uint16_t> depth, normals;
  codes.Counts[5] += 1;
  EXPECT_THROW(
    coding::FromResiduals(codes.Grid(), codes.Depth, codes.Normals, Layers, depth, normals),
    std::invalid_argument);
  codes.Counts[5] = 4000000000u;
  EXPECT_THROW(
    coding::FromResiduals(codes.Grid(), codes.Depth, codes.Normals, Layers, depth, normals),
    std::invalid_argument);
  codes = RandomCodes<std::uint16_t>(4, 3, 9);
  codes.Counts.pop_back();
  EXPECT_THROW(
    coding::ToResiduals(codes.Grid(), codes.Depth, codes.Normals, Layers, depth, normals),
    std::invalid_argument);
  codes = RandomCodes<std::uint16_t>(4, 3, 9);
  std::vector<std::uint16_t> inPlace = codes.Depth;
  EXPECT_THROW(
    coding::FromResiduals(codes.Grid(), inPlace, codes.Normals, Layers, inPlace, normals),
    std::invalid_argument);
  codes.Normals.pop_back();
  EXPECT_THROW(
    coding::ToResiduals(codes.Grid(), codes.Depth, codes.Normals, Layers, depth, normals),
    std::invalid_argument);
}

} // namespace
