// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>

namespace raysuite::fluid
{

/// Real-valued input read in place, in doubles or in floats (the caller's
/// arrays as they are: a float particle set is not copied into doubles just
/// to be read once). Values come out as double.
struct RealInput
{
  const double* Doubles = nullptr;
  const float* Floats = nullptr;

  RealInput() = default;
  RealInput(const double* values) // NOLINT: a plain pointer is an input in doubles
    : Doubles(values)
  {
  }
  RealInput(const float* values) // NOLINT: and in floats
    : Floats(values)
  {
  }

  explicit operator bool() const { return this->Doubles || this->Floats; }
  double operator[](std::size_t i) const
  {
    return this->Doubles ? this->Doubles[i] : double(this->Floats[i]);
  }
};

} // namespace raysuite::fluid
