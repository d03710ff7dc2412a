// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstddef>

namespace raysuite::tv
{

/// Which value of each tuple of a multi-component array the volume renders,
/// as ParaView's Volume representation does (vtkSmartVolumeMapper's vector
/// modes): one component, or the Euclidean norm of all of them. An array of
/// one component always renders that component.
struct TupleValues
{
  int Components = 1;
  int Component = 0;      ///< in [0, Components)
  bool Magnitude = false; ///< only with several components

  bool operator==(const TupleValues& o) const
  {
    return Components == o.Components && Component == o.Component && Magnitude == o.Magnitude;
  }
  bool operator!=(const TupleValues& o) const { return !(*this == o); }

  /// One float per tuple of count tuples of Components values each (x
  /// fastest), into out: once per input change, so the sampling loop reads
  /// plain floats.
  template <typename T>
  void Extract(const T* tuples, std::size_t count, float* out) const
  {
    const std::size_t n = std::size_t(Components);
    const bool magnitude = Magnitude && Components > 1;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1 << 14),
      [&](const tbb::blocked_range<std::size_t>& r)
      {
        for (std::size_t i = r.begin(); i < r.end(); ++i)
        {
          const T* tuple = tuples + i * n;
          if (!magnitude)
          {
            out[i] = float(tuple[Component]);
            continue;
          }
          double sum = 0; // in double, as vtkImageMagnitude
          for (std::size_t c = 0; c < n; ++c)
            sum += double(tuple[c]) * double(tuple[c]);
          out[i] = float(std::sqrt(sum));
        }
      });
  }
};

} // namespace raysuite::tv
