// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace raysuite::tv
{

/// Colour and opacity over a scalar range as a table (like ParaView's
/// colour and scalar opacity functions sampled), opacity per unit length.
/// For a sample distance it gives premultiplied RGBA with the opacity
/// corrected to that distance: 1 - (1 - a)^(step / unit).
class TransferFunction
{
public:
  /// rgba: n entries of non-premultiplied colour and opacity in [0, 1] over
  /// [low, high]; values outside clamp to the end entries.
  TransferFunction(
    std::vector<std::array<float, 4>> rgba, double low, double high, double unitDistance = 1.0);

  /// The table for one sample distance, premultiplied.
  std::vector<std::array<float, 4>> ForStep(double step) const;

  /// Entry index of a value.
  int Index(double value) const
  {
    const double t = (value - Low) * Scale;
    return t <= 0 ? 0 : (t >= double(Size - 1) ? Size - 1 : int(t + 0.5));
  }
  /// Whether every value in [low, high] is fully transparent.
  bool Transparent(double low, double high) const;
  int GetSize() const { return Size; }
  /// Opacity of entry i (per unit length, not premultiplied).
  float Opacity(int i) const { return Table[std::size_t(i)][3]; }
  double GetLow() const { return Low; }
  double GetScale() const { return Scale; }

private:
  std::vector<std::array<float, 4>> Table;
  double Low, High, Scale, Unit;
  int Size;
};

} // namespace raysuite::tv
