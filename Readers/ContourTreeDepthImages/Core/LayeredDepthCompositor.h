// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "LdiBundle.h"

#include <array>
#include <cstdint>
#include <vector>

namespace raysuite::ctdi
{

/// How one branch looks.
struct BranchAppearance
{
  float Color[3] = { 1, 1, 1 };
  float Opacity = 1;
};

/// A colour the user chose for one branch, by its stable id.
struct BranchColor
{
  std::int64_t Id = 0;
  float Color[3] = { 1, 1, 1 };
};

struct ShadingOptions
{
  float Ambient = 0.25f, Diffuse = 0.7f, Specular = 0.25f, SpecularPower = 24.f;
  /// Angle-based view-dependent transparency (Hummel et al. 2010): a
  /// fragment seen at angle theta has opacity 1 - (1 - a)^(1 / cos theta),
  /// so surfaces seen edge-on stay visible and those facing the viewer let
  /// the layers behind show.
  bool ViewDependentTransparency = true;
  std::array<float, 4> Background{ 0, 0, 0, 0 };
};

enum class BranchColorMap
{
  HSV,       ///< the thesis' hue ramp
  CoolToWarm ///< Moreland's diverging map (ParaView's default)
};

/// Composites the fragments of a layered depth image (thesis 4.7): per
/// pixel front to back (the same picture as back to front, but it can stop
/// once a pixel is opaque), Phong-shaded from the stored normals with a
/// headlight, each branch with its colour and opacity.
class LayeredDepthCompositor
{
public:
  LayeredDepthCompositor();

  /// rgba: Width*Height*4 bytes, row 0 at the bottom.
  void Composite(const ldi::View& view, const std::vector<BranchAppearance>& branches,
    const ShadingOptions& options, std::vector<std::uint8_t>& rgba) const;

  /// Colour of each branch by the mean of its saddle and extremum value,
  /// normalised over all branches.
  static std::vector<BranchAppearance> ColorByValue(
    const std::vector<ldi::Branch>& branches, BranchColorMap map, float opacity);

  /// The chosen colours over looks (one per branch, in branches' order):
  /// the colour of every branch whose id has one.
  static void OverrideColors(const std::vector<ldi::Branch>& branches,
    const std::vector<BranchColor>& chosen, std::vector<BranchAppearance>& looks);

private:
  std::vector<std::array<float, 3>> Normals; ///< decoded, one per 16-bit code
};

} // namespace raysuite::ctdi
