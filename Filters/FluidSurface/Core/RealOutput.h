// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cstddef>

namespace raysuite::fluid
{

/// Where the core writes one real-valued result, width values per row: in
/// doubles, or in floats where the caller keeps its results in single
/// precision (particles given in float: the kernel arrays are then half the
/// memory, and no more precise than the positions they come from). The core
/// computes in double either way.
struct RealOutput
{
  double* Doubles = nullptr;
  float* Floats = nullptr;

  RealOutput() = default;
  RealOutput(double* values) // NOLINT: a plain pointer is an output in doubles
    : Doubles(values)
  {
  }
  RealOutput(float* values) // NOLINT: and in floats
    : Floats(values)
  {
  }

  explicit operator bool() const { return this->Doubles || this->Floats; }

  void Put(std::size_t width, std::size_t row, const double* values) const
  {
    if (this->Doubles)
    {
      std::copy_n(values, width, this->Doubles + width * row);
    }
    else if (this->Floats)
    {
      std::copy_n(values, width, this->Floats + width * row);
    }
  }

  /// The values Put into row (a result on its way elsewhere).
  void Get(std::size_t width, std::size_t row, double* values) const
  {
    if (this->Doubles)
    {
      std::copy_n(this->Doubles + width * row, width, values);
    }
    else if (this->Floats)
    {
      std::copy_n(this->Floats + width * row, width, values);
    }
  }

  void Fill(std::size_t width, std::size_t row, double value) const
  {
    if (this->Doubles)
    {
      std::fill_n(this->Doubles + width * row, width, value);
    }
    else if (this->Floats)
    {
      std::fill_n(this->Floats + width * row, width, float(value));
    }
  }
};

} // namespace raysuite::fluid
