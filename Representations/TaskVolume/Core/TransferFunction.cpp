// SPDX-License-Identifier: BSD-3-Clause
#include "TransferFunction.h"

#include <cmath>
#include <stdexcept>

namespace raysuite::tv
{

TransferFunction::TransferFunction(
  std::vector<std::array<float, 4>> rgba, double low, double high, double unit)
  : Table(std::move(rgba))
  , Low(low)
  , High(high)
  , Unit(unit)
  , Size(int(Table.size()))
{
  if (Size < 2)
    throw std::invalid_argument("a transfer function needs at least two entries");
  if (!(high > low) || !std::isfinite(low) || !std::isfinite(high))
    throw std::invalid_argument("transfer function range must be finite and not empty");
  if (!(unit > 0))
    throw std::invalid_argument("transfer function unit distance must be positive");
  Scale = double(Size - 1) / (high - low);
}

std::vector<std::array<float, 4>> TransferFunction::ForStep(double step) const
{
  std::vector<std::array<float, 4>> out(Table.size());
  for (std::size_t i = 0; i < Table.size(); ++i)
  {
    const float a =
      float(1.0 - std::pow(1.0 - std::min(1.0f, std::max(0.0f, Table[i][3])), step / Unit));
    out[i] = { Table[i][0] * a, Table[i][1] * a, Table[i][2] * a, a };
  }
  return out;
}

bool TransferFunction::Transparent(double low, double high) const
{
  // Interpolation between entries is nearest-entry, so the entries the
  // range maps to decide.
  for (int i = Index(low); i <= Index(high); ++i)
    if (Table[std::size_t(i)][3] > 0)
      return false;
  return true;
}

} // namespace raysuite::tv
