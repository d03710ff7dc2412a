// SPDX-License-Identifier: BSD-3-Clause
// Two-byte normals (thesis 4.6): the spheremap transform of Pranckevicius,
// "Compact Normal Storage for Small G-Buffers" (2010, method #4), 8 bits per
// component. A unit normal n maps to the disc point
//   e = n.xy / sqrt(8 n.z + 8) + 1/2   (|e - 1/2| <= 1/2),
// which decodes as f = 4 e - 2, n = (f sqrt(1 - |f|^2/4), 1 - |f|^2/2).
// +z (towards the camera) is resolved best; the whole rim |e - 1/2| = 1/2
// is -z, so precision falls off towards -z.
//
// Measured over 2M random directions (TestNormalEncoding): mean error 0.39
// degrees, at most 0.69 degrees for n.z >= 0 and 7.2 degrees near -z.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace raysuite::ldi
{

/// Decodes a code of EncodeNormal to a unit normal. Every one of the 65536
/// codes decodes to a finite unit vector (codes outside the disc, which
/// EncodeNormal never makes, snap to its rim).
inline void DecodeNormal(std::uint16_t code, float n[3])
{
  float fx = float(code & 0xffu) * (4.0f / 255.0f) - 2.0f;
  float fy = float(code >> 8) * (4.0f / 255.0f) - 2.0f;
  float f = fx * fx + fy * fy;
  if (f > 4.0f)
  {
    const float s = 2.0f / std::sqrt(f);
    fx *= s;
    fy *= s;
    f = 4.0f;
  }
  const float g = std::sqrt(std::max(0.0f, 1.0f - 0.25f * f));
  n[0] = fx * g;
  n[1] = fy * g;
  n[2] = 1.0f - 0.5f * f;
  const float length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  n[0] /= length;
  n[1] /= length;
  n[2] /= length;
}

/// Encodes a normal in two bytes: x code in the low byte, y code in the high
/// byte. n need not be unit length; a zero or non-finite normal encodes +z.
/// Of the four codes around the exact disc point it keeps the one that
/// decodes closest to n (plain rounding errs up to 0.87 / 11.6 degrees).
inline std::uint16_t EncodeNormal(const float n[3])
{
  double x = n[0], y = n[1], z = n[2];
  const double length = std::sqrt(x * x + y * y + z * z);
  if (!(length > 0.0) || !std::isfinite(length))
  {
    x = 0.0;
    y = 0.0;
    z = 1.0;
  }
  else
  {
    x /= length;
    y /= length;
    z /= length;
  }
  // Disc radius sqrt((1 - z) / 8) along the direction of n.xy; 1 - z and
  // 1 + z are formed without cancellation (8 z + 8 loses all digits near
  // z = -1 in floating point).
  const double s = x * x + y * y;
  double ex = 0.5, ey = 0.5;
  if (s > 0.0)
  {
    const double oneMinusZ = z >= 0.0 ? s / (1.0 + z) : 1.0 - z;
    const double r = std::sqrt(oneMinusZ / 8.0 / s);
    ex += x * r;
    ey += y * r;
  }
  else if (z < 0.0)
  {
    ex = 1.0; // any rim point is -z
  }
  const int x0 = std::clamp(int(std::floor(ex * 255.0)), 0, 254);
  const int y0 = std::clamp(int(std::floor(ey * 255.0)), 0, 254);
  std::uint16_t best = 0;
  double bestCosine = -2.0;
  for (int dy = 0; dy < 2; ++dy)
  {
    for (int dx = 0; dx < 2; ++dx)
    {
      const auto code = std::uint16_t((x0 + dx) | ((y0 + dy) << 8));
      float m[3];
      DecodeNormal(code, m);
      const double cosine = m[0] * x + m[1] * y + m[2] * z;
      if (cosine > bestCosine)
      {
        bestCosine = cosine;
        best = code;
      }
    }
  }
  return best;
}

} // namespace raysuite::ldi
