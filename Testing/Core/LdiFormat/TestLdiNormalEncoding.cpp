// SPDX-License-Identifier: BSD-3-Clause
// The two-byte spheremap normal encoding: angular error bounds over the
// whole sphere and at the poles, every code decodes to a finite unit
// vector, degenerate inputs.
#include "NormalEncoding.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace
{
using raysuite::ldi::DecodeNormal;
using raysuite::ldi::EncodeNormal;

/// Degrees between n (any length) and the decoding of its code.
double ErrorDegrees(const float n[3])
{
  float m[3];
  DecodeNormal(EncodeNormal(n), m);
  const double length = std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]);
  const double cosine = (double(m[0]) * n[0] + double(m[1]) * n[1] + double(m[2]) * n[2]) / length;
  return std::acos(std::clamp(cosine, -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
}

TEST(LdiNormalEncoding, ErrorOverTheSphere)
{
  // A Fibonacci sphere (even coverage) plus random directions.
  double worstFront = 0.0, worstBack = 0.0, sum = 0.0;
  const int fibonacci = 100000, random = 100000;
  std::mt19937 rng(3);
  std::normal_distribution<float> gauss;
  for (int i = 0; i < fibonacci + random; ++i)
  {
    float n[3];
    if (i < fibonacci)
    {
      const double z = 1.0 - 2.0 * (i + 0.5) / fibonacci;
      const double r = std::sqrt(1.0 - z * z);
      const double phi = i * 2.399963229728653; // golden angle
      n[0] = float(r * std::cos(phi));
      n[1] = float(r * std::sin(phi));
      n[2] = float(z);
    }
    else
    {
      n[0] = gauss(rng);
      n[1] = gauss(rng);
      n[2] = gauss(rng);
    }
    const double error = ErrorDegrees(n);
    ASSERT_FALSE(std::isnan(error));
    (n[2] >= 0.0f ? worstFront : worstBack) =
      std::max(n[2] >= 0.0f ? worstFront : worstBack, error);
    sum += error;
  }
  // Measured: 0.69 degrees facing the camera, 7.2 near -z, mean 0.39.
  EXPECT_LT(worstFront, 0.75);
  EXPECT_LT(worstBack, 7.5);
  EXPECT_LT(sum / (fibonacci + random), 0.45);
}

TEST(LdiNormalEncoding, Poles)
{
  const float up[3] = { 0.0f, 0.0f, 1.0f };
  const float down[3] = { 0.0f, 0.0f, -1.0f };
  EXPECT_LT(ErrorDegrees(up), 0.7);
  EXPECT_LT(ErrorDegrees(down), 1e-3);
  // Next to -z, where 8 z + 8 cancels in floating point.
  for (const float tiny : { 1e-7f, 1e-5f, 1e-4f, 1e-3f, 1e-2f })
  {
    const float nearDown[3] = { tiny, 3.0f * tiny, -1.0f };
    EXPECT_LT(ErrorDegrees(nearDown), 7.5) << tiny;
    const float nearUp[3] = { -tiny, tiny, 1.0f };
    EXPECT_LT(ErrorDegrees(nearUp), 0.75) << tiny;
  }
  // The axes of the disc.
  for (int axis = 0; axis < 2; ++axis)
  {
    for (const float sign : { -1.0f, 1.0f })
    {
      float n[3] = { 0.0f, 0.0f, 0.0f };
      n[axis] = sign;
      EXPECT_LT(ErrorDegrees(n), 0.75) << axis << " " << sign;
    }
  }
}

TEST(LdiNormalEncoding, EveryCodeDecodesToAFiniteUnitVector)
{
  for (std::uint32_t code = 0; code <= 0xffff; ++code)
  {
    float n[3];
    DecodeNormal(std::uint16_t(code), n);
    ASSERT_TRUE(std::isfinite(n[0]) && std::isfinite(n[1]) && std::isfinite(n[2])) << code;
    ASSERT_NEAR(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1.0f, 1e-5f) << code;
  }
}

TEST(LdiNormalEncoding, LengthDoesNotMatterAndDegenerateInputsAreUp)
{
  const float n[3] = { 0.2f, -0.7f, 0.4f };
  const float longer[3] = { 20.0f, -70.0f, 40.0f };
  const float shorter[3] = { 2e-20f, -7e-20f, 4e-20f };
  EXPECT_EQ(EncodeNormal(n), EncodeNormal(longer));
  EXPECT_EQ(EncodeNormal(n), EncodeNormal(shorter));
  const float up[3] = { 0.0f, 0.0f, 1.0f };
  const float zero[3] = { 0.0f, 0.0f, 0.0f };
  const float nan[3] = { std::nanf(""), 0.0f, 1.0f };
  const float inf[3] = { std::numeric_limits<float>::infinity(), 0.0f, 0.0f };
  EXPECT_EQ(EncodeNormal(zero), EncodeNormal(up));
  EXPECT_EQ(EncodeNormal(nan), EncodeNormal(up));
  EXPECT_EQ(EncodeNormal(inf), EncodeNormal(up));
}

} // namespace
